#include "stereo/stereo_supervisor.h"

#include <cmath>

namespace lagr::stereo {

namespace {

Status check_label_params(const LabelParams& p, Error* err) {
  auto bad = [err](const char* name, double v) {
    return fail(err, Status::kInvalidArgument, "stereo supervisor: %s = %g is out of range", name, v);
  };
  if (!(p.ground_max_m > 0)) return bad("ground_max_m", p.ground_max_m);
  if (!(p.obstacle_min_m >= p.ground_max_m)) return bad("obstacle_min_m", p.obstacle_min_m);
  if (!(p.plane_margin_m >= 0)) return bad("plane_margin_m", p.plane_margin_m);
  if (!(p.hill_mean_max_m >= 0 && p.hill_var_max_m2 >= 0)) return bad("hill thresholds", p.hill_mean_max_m);
  if (!(p.hill_max_slope_deg >= 0 && p.hill_max_slope_deg < 90)) return bad("hill_max_slope_deg", p.hill_max_slope_deg);
  if (!(p.grass_mean_max_m >= 0 && p.grass_var_max_m2 >= 0)) return bad("grass thresholds", p.grass_mean_max_m);
  if (!(p.moment_clamp_m > 0)) return bad("moment_clamp_m", p.moment_clamp_m);
  if (!(p.min_support_frac > 0 && p.min_support_frac <= 1)) return bad("min_support_frac", p.min_support_frac);
  if (p.min_points < 1) return bad("min_points", p.min_points);
  if (!(p.super_support_frac >= p.min_support_frac && p.super_support_frac <= 1)) {
    return bad("super_support_frac", p.super_support_frac);
  }
  const double fracs[] = {p.super_ground_min_frac,   p.ground_min_frac,          p.obstacle_min_frac,
                          p.super_obstacle_min_frac, p.footline_min_ground_frac, p.footline_min_obstacle_frac};
  for (double f : fracs) {
    if (!(f >= 0 && f <= 1)) return bad("a share threshold", f);
  }
  if (p.foot_min_points < 1) return bad("foot_min_points", p.foot_min_points);
  if (!(p.foot_min_per_cell >= 0)) return bad("foot_min_per_cell", p.foot_min_per_cell);
  if (!(p.foot_centred_frac >= 0 && p.foot_centred_frac <= 1)) return bad("foot_centred_frac", p.foot_centred_frac);
  if (!(p.footline_max_obstacle_frac > 0 && p.footline_max_obstacle_frac <= 1)) {
    return bad("footline_max_obstacle_frac", p.footline_max_obstacle_frac);
  }
  return Status::kOk;
}

// Sum over cells [i0, i1) x [j0, j1) of an integral image with `stride` entries per row.
template <typename T>
T box_sum(const T* ii, int stride, int i0, int j0, int i1, int j1) {
  return ii[j1 * stride + i1] - ii[j0 * stride + i1] - ii[j1 * stride + i0] + ii[j0 * stride + i0];
}

int clamp_int(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace

const char* supervisor_verdict_name(SupervisorVerdict v) {
  switch (v) {
    case SupervisorVerdict::kOk:
      return "ok";
    case SupervisorVerdict::kNotProcessed:
      return "no frame processed";
    case SupervisorVerdict::kNoPoints:
      return "no points";
    case SupervisorVerdict::kNoGroundPlane:
      return "no ground plane";
  }
  return "?";
}

Status StereoSupervisor::init(const StereoCalib& calib, const SupervisorParams& params, Error* err) {
  if (ready_) return fail(err, Status::kInvalidArgument, "stereo supervisor: already initialised");
  Status s = model_.init(calib, err);
  if (s == Status::kOk) s = check_label_params(params.labels, err);
  if (s == Status::kOk) s = grid_.init(model_, params.grid, err);
  if (s == Status::kOk) s = fitter_.init(params.planes, err);
  if (s != Status::kOk) return s;
  params_ = params;
  calibrated_ground_ = calibrated_ground_plane();
  const size_t cells = static_cast<size_t>(grid_.cell_count());
  const size_t ii = static_cast<size_t>(grid_.cols() + 1) * (grid_.rows() + 1);
  const size_t bytes = cells * (3 * sizeof(float) + 2 + 3 * sizeof(float) + sizeof(int32_t)) +
                       ii * (4 * sizeof(int32_t) + 7 * sizeof(double)) + 20 * (kRowPadBytes + kImageAlignBytes);
  s = pool_.init(bytes, err);
  constexpr int kBuffers = 20;
  void* p[kBuffers] = {};
  const size_t sizes[kBuffers] = {
      cells * sizeof(float), cells * sizeof(float),   cells * sizeof(float), cells,
      cells * sizeof(float), cells * sizeof(int32_t), cells * sizeof(float), cells * sizeof(float),
      ii * sizeof(int32_t),  ii * sizeof(int32_t),    ii * sizeof(int32_t),  ii * sizeof(int32_t),
      ii * sizeof(double),   ii * sizeof(double),     ii * sizeof(double),   ii * sizeof(double),
      ii * sizeof(double),   ii * sizeof(double),     ii * sizeof(double),   cells};
  for (int k = 0; k < kBuffers && s == Status::kOk; ++k) s = pool_.alloc_raw(sizes[k], &p[k], err);
  if (s != Status::kOk) return s;
  px_ = static_cast<float*>(p[0]);
  py_ = static_cast<float*>(p[1]);
  pz_ = static_cast<float*>(p[2]);
  cell_class_ = static_cast<uint8_t*>(p[3]);
  cell_height_ = static_cast<float*>(p[4]);
  cell_feet_ = static_cast<int32_t*>(p[5]);
  cell_foot_x_ = static_cast<float*>(p[6]);
  cell_foot_y_ = static_cast<float*>(p[7]);
  ii_valid_ = static_cast<int32_t*>(p[8]);
  ii_ground_ = static_cast<int32_t*>(p[9]);
  ii_obstacle_ = static_cast<int32_t*>(p[10]);
  ii_feet_ = static_cast<int32_t*>(p[11]);
  ii_h_ = static_cast<double*>(p[12]);
  ii_h2_ = static_cast<double*>(p[13]);
  ii_fx_ = static_cast<double*>(p[14]);
  ii_fy_ = static_cast<double*>(p[15]);
  ii_r_ = static_cast<double*>(p[16]);
  ii_r2_ = static_cast<double*>(p[17]);
  ii_hr_ = static_cast<double*>(p[18]);
  cell_plane_ = static_cast<uint8_t*>(p[19]);
  ready_ = true;
  return Status::kOk;
}

Status StereoSupervisor::set_camera(const StereoCalib& calib, Error* err) {
  if (!ready_) return fail(err, Status::kInvalidArgument, "stereo supervisor: not initialised");
  StereoCameraModel model;  // the grid refuses another image size
  Status s = model.init(calib, err);
  if (s != Status::kOk) return s;
  if ((s = grid_.set_camera(model, err)) != Status::kOk) return s;
  model_ = model;
  frame_ = SupervisorFrame();
  return Status::kOk;
}

const GroundPlane& StereoSupervisor::ground() const {
  return frame_.plane_count > 0 ? frame_.planes[0] : calibrated_ground_;
}

Status StereoSupervisor::process_disparity(ConstImageU16 disparity_q8, uint64_t t_us, Error* err) {
  if (!ready_) return fail(err, Status::kInvalidArgument, "stereo supervisor: not initialised");
  const Status s = grid_.from_disparity(disparity_q8, err);
  if (s != Status::kOk) return s;
  return finish_frame(t_us, err);
}

Status StereoSupervisor::process_depth(ConstImageU16 depth, double metres_per_unit, uint64_t t_us, Error* err) {
  if (!ready_) return fail(err, Status::kInvalidArgument, "stereo supervisor: not initialised");
  const Status s = grid_.from_depth(depth, metres_per_unit, err);
  if (s != Status::kOk) return s;
  return finish_frame(t_us, err);
}

Status StereoSupervisor::finish_frame(uint64_t t_us, Error* err) {
  frame_ = SupervisorFrame();
  frame_.t_us = t_us;
  const int cells = grid_.cell_count();
  const uint8_t* valid = grid_.valid();
  int n = 0;
  for (int k = 0; k < cells; ++k) {
    if (!valid[k]) continue;
    px_[n] = grid_.x()[k];
    py_[n] = grid_.y()[k];
    pz_[n] = grid_.z()[k];
    ++n;
  }
  frame_.points = n;
  Status result = Status::kOk;
  if (n == 0) {
    frame_.verdict = SupervisorVerdict::kNoPoints;
    result = fail(err, Status::kNoData, "no labels: none of %d measured points lies within %.1f..%.1f m",
                  grid_.measured_count(), params_.grid.min_range_m, params_.grid.max_range_m);
  } else {
    Error fit_err;
    const Eigen::Vector3f camera = model_.T_vehicle_from_camera().translation().cast<float>();
    const Status fs = fitter_.fit(px_, py_, pz_, n, camera, frame_.planes, &frame_.plane_count, &frame_.fit, &fit_err);
    if (fs != Status::kOk) {
      frame_.verdict = SupervisorVerdict::kNoGroundPlane;
      result = fail(err, Status::kNoData, "no labels: %s", fit_err.message);
    } else {
      frame_.verdict = SupervisorVerdict::kOk;
    }
  }
  classify_points();
  build_integrals();
  return result;
}

// Step 3 and 4: heights, classes, feet.
void StereoSupervisor::classify_points() {
  const int cells = grid_.cell_count(), cols = grid_.cols(), rows = grid_.rows(), stride = grid_.stride_px();
  const uint8_t* valid = grid_.valid();
  const float* X = grid_.x();
  const float* Y = grid_.y();
  const float* Z = grid_.z();
  for (int k = 0; k < cells; ++k) cell_feet_[k] = 0;
  const bool planes = frame_.plane_count > 0;
  if (!planes) {  // nothing can be claimed: no classes, no feet
    for (int k = 0; k < cells; ++k) {
      cell_class_[k] = kPointNone;
      cell_plane_[k] = 0;
      cell_height_[k] = 0;
      cell_foot_x_[k] = 0;
      cell_foot_y_[k] = 0;
    }
    return;
  }
  const LabelParams& lp = params_.labels;
  const float ground_max = static_cast<float>(lp.ground_max_m);
  const float obstacle_min = static_cast<float>(lp.obstacle_min_m);
  const float margin = static_cast<float>(lp.plane_margin_m);
  // Vehicle -> camera for re-projecting the feet.
  const Eigen::Matrix3f Rcv = model_.T_camera_from_vehicle().linear().cast<float>();
  const Eigen::Vector3f tcv = model_.T_camera_from_vehicle().translation().cast<float>();
  const StereoCalib& c = model_.calib();
  const float fx = static_cast<float>(c.fx_px), fy = static_cast<float>(c.fy_px);
  const float cx = static_cast<float>(c.cx_px), cy = static_cast<float>(c.cy_px);
  const float inv_stride = 1.0f / static_cast<float>(stride);
  int n_ground = 0, n_obstacle = 0, n_unsure = 0;
  for (int k = 0; k < cells; ++k) {
    if (!valid[k]) {
      cell_class_[k] = kPointNone;
      cell_plane_[k] = 0;
      cell_height_[k] = 0;
      cell_foot_x_[k] = 0;
      cell_foot_y_[k] = 0;
      continue;
    }
    const float x = X[k], y = Y[k], z = Z[k];
    int best = 0;
    float h = frame_.planes[0].height_m(x, y, z);
    for (int p = 1; p < frame_.plane_count; ++p) {
      const GroundPlane& g = frame_.planes[p];
      if (x < g.x_min_m - margin || x > g.x_max_m + margin || y < g.y_min_m - margin || y > g.y_max_m + margin)
        continue;
      const float hp = g.height_m(x, y, z);
      if (std::fabs(hp) < std::fabs(h)) {
        h = hp;
        best = p;
      }
    }
    const Eigen::Vector3f& nrm = frame_.planes[best].normal;
    const float foot_x = x - h * nrm.x(), foot_y = y - h * nrm.y(), foot_z = z - h * nrm.z();
    cell_height_[k] = h;
    cell_plane_[k] = static_cast<uint8_t>(best);
    cell_foot_x_[k] = foot_x;
    cell_foot_y_[k] = foot_y;
    uint8_t cls;
    if (std::fabs(h) <= ground_max) {
      cls = kPointGround;
      ++n_ground;
    } else if (h >= obstacle_min) {
      cls = kPointObstacle;
      ++n_obstacle;
      const Eigen::Vector3f q = Rcv * Eigen::Vector3f(foot_x, foot_y, foot_z) + tcv;
      if (q.z() > 1e-3f) {
        const float u = fx * q.x() / q.z() + cx, v = fy * q.y() / q.z() + cy;
        const int i = static_cast<int>(std::floor(u * inv_stride)), j = static_cast<int>(std::floor(v * inv_stride));
        if (i >= 0 && i < cols && j >= 0 && j < rows) ++cell_feet_[j * cols + i];
      }
    } else {
      cls = kPointUnsure;
      ++n_unsure;
    }
    cell_class_[k] = cls;
  }
  frame_.ground_points = n_ground;
  frame_.obstacle_points = n_obstacle;
  frame_.unsure_points = n_unsure;
}

// Step 5: one pass of running row sums added to the row above.
void StereoSupervisor::build_integrals() {
  const int cols = grid_.cols(), rows = grid_.rows(), s = cols + 1;
  const float clamp = static_cast<float>(params_.labels.moment_clamp_m);
  for (int i = 0; i <= cols; ++i) {
    ii_valid_[i] = ii_ground_[i] = ii_obstacle_[i] = ii_feet_[i] = 0;
    ii_h_[i] = ii_h2_[i] = ii_fx_[i] = ii_fy_[i] = ii_r_[i] = ii_r2_[i] = ii_hr_[i] = 0;
  }
  for (int j = 0; j < rows; ++j) {
    const int o = (j + 1) * s, up = j * s, base = j * cols;
    ii_valid_[o] = ii_ground_[o] = ii_obstacle_[o] = ii_feet_[o] = 0;
    ii_h_[o] = ii_h2_[o] = ii_fx_[o] = ii_fy_[o] = ii_r_[o] = ii_r2_[o] = ii_hr_[o] = 0;
    int32_t rv = 0, rg = 0, ro = 0, rf = 0;
    double rh = 0, rh2 = 0, rx = 0, ry = 0, rr = 0, rr2 = 0, rhr = 0;
    for (int i = 0; i < cols; ++i) {
      const int k = base + i;
      const uint8_t cls = cell_class_[k];
      if (cls != kPointNone) {
        const float raw = cell_height_[k];
        const float h = raw > clamp ? clamp : (raw < -clamp ? -clamp : raw);
        ++rv;
        rg += cls == kPointGround;
        ro += cls == kPointObstacle;
        rh += h;
        rh2 += static_cast<double>(h) * h;
        rx += cell_foot_x_[k];
        ry += cell_foot_y_[k];
        const double range = std::sqrt(cell_foot_x_[k] * cell_foot_x_[k] + cell_foot_y_[k] * cell_foot_y_[k]);
        rr += range;
        rr2 += range * range;
        rhr += h * range;
      }
      rf += cell_feet_[k];
      const int w = o + i + 1, a = up + i + 1;
      ii_valid_[w] = ii_valid_[a] + rv;
      ii_ground_[w] = ii_ground_[a] + rg;
      ii_obstacle_[w] = ii_obstacle_[a] + ro;
      ii_feet_[w] = ii_feet_[a] + rf;
      ii_h_[w] = ii_h_[a] + rh;
      ii_h2_[w] = ii_h2_[a] + rh2;
      ii_fx_[w] = ii_fx_[a] + rx;
      ii_fy_[w] = ii_fy_[a] + ry;
      ii_r_[w] = ii_r_[a] + rr;
      ii_r2_[w] = ii_r2_[a] + rr2;
      ii_hr_[w] = ii_hr_[a] + rhr;
    }
  }
}

void StereoSupervisor::label_one(const WindowRect& r, float scale, WindowLabel* out) const {
  *out = WindowLabel();
  out->ground_x_m = out->ground_y_m = NAN;
  const LabelParams& lp = params_.labels;
  const int cols = grid_.cols(), rows = grid_.rows(), stride = grid_.stride_px(), s = cols + 1;
  const float half = static_cast<float>(stride / 2);
  const float x0 = r.x * scale, x1 = (r.x + r.w) * scale, y0 = r.y * scale, y1 = (r.y + r.h) * scale;
  if (!(x1 > x0) || !(y1 > y0) || !std::isfinite(x0 + x1 + y0 + y1)) return;
  // Cells whose sampled pixel (i * stride + stride / 2) lies in [x0, x1).
  const double lim = 4.0 * (cols + rows + 4);  // keeps far-off windows' cell indices in int range
  auto cell_of = [&](float p) {
    return static_cast<int>(std::fmax(-lim, std::fmin(lim, std::ceil((p - half) / stride))));
  };
  const int i0 = cell_of(x0), i1 = cell_of(x1), j0 = cell_of(y0), j1 = cell_of(y1);
  const int total = (i1 - i0) * (j1 - j0);
  if (total <= 0) return;
  out->cells = static_cast<uint16_t>(total > 65535 ? 65535 : total);
  const int a0 = clamp_int(i0, 0, cols), a1 = clamp_int(i1, 0, cols), b0 = clamp_int(j0, 0, rows),
            b1 = clamp_int(j1, 0, rows);
  const int n = box_sum(ii_valid_, s, a0, b0, a1, b1);
  out->points = static_cast<uint16_t>(n > 65535 ? 65535 : n);
  if (n == 0 || frame_.plane_count == 0) {
    GroundPoint g;
    if (frame_.plane_count > 0 && ground_from_pixel(0.5 * (x0 + x1), 0.5 * (y0 + y1), &g)) {
      out->ground_x_m = static_cast<float>(g.x_m);
      out->ground_y_m = static_cast<float>(g.y_m);
    }
    return;
  }
  const double inv_n = 1.0 / n;
  const double mean = box_sum(ii_h_, s, a0, b0, a1, b1) * inv_n;
  const double var = std::fmax(0.0, box_sum(ii_h2_, s, a0, b0, a1, b1) * inv_n - mean * mean);
  out->mean_height_m = static_cast<float>(mean);
  out->height_var_m2 = static_cast<float>(var);
  out->ground_x_m = static_cast<float>(box_sum(ii_fx_, s, a0, b0, a1, b1) * inv_n);
  out->ground_y_m = static_cast<float>(box_sum(ii_fy_, s, a0, b0, a1, b1) * inv_n);
  const double support = static_cast<double>(n) / total;
  if (support < lp.min_support_frac || n < lp.min_points) return;
  const double g = box_sum(ii_ground_, s, a0, b0, a1, b1) * inv_n;
  const double o = box_sum(ii_obstacle_, s, a0, b0, a1, b1) * inv_n;
  // Feet in the central band (the middle half of the rows) against all the window's feet.
  const int cj0 = j0 + (j1 - j0) / 4, cj1 = j1 - (j1 - j0) / 4;
  const int feet = box_sum(ii_feet_, s, a0, clamp_int(cj0, 0, rows), a1, clamp_int(cj1, 0, rows));
  const int feet_all = box_sum(ii_feet_, s, a0, b0, a1, b1);
  const bool feet_centred = feet >= lp.foot_min_points && feet >= lp.foot_min_per_cell * (i1 - i0) * (cj1 - cj0) &&
                            feet >= lp.foot_centred_frac * feet_all;
  const double mean_r = box_sum(ii_r_, s, a0, b0, a1, b1) * inv_n;
  const double var_r = std::fmax(0.0, box_sum(ii_r2_, s, a0, b0, a1, b1) * inv_n - mean_r * mean_r);
  const double tan_hill = std::tan(lp.hill_max_slope_deg * M_PI / 180.0);
  const bool hillside =
      mean >= 0 && mean < lp.hill_mean_max_m && var < lp.hill_var_max_m2 && var <= tan_hill * tan_hill * var_r;
  const bool low_vegetation = std::fabs(mean) < lp.grass_mean_max_m && var < lp.grass_var_max_m2;
  auto set = [out, support](uint8_t label, double agree) {
    out->label = label;
    out->confidence = static_cast<float>(support * agree);
  };
  if (o >= lp.super_obstacle_min_frac && support >= lp.super_support_frac && !hillside && !low_vegetation) {
    set(msg::kSuperObstacle, o);
  } else if (feet_centred && g >= lp.footline_min_ground_frac && o >= lp.footline_min_obstacle_frac &&
             o < lp.footline_max_obstacle_frac) {
    set(msg::kFootline, g + o);
  } else if (o >= lp.obstacle_min_frac && !hillside && !low_vegetation) {
    set(msg::kObstacle, o);
  } else if (g >= lp.super_ground_min_frac && o == 0 && support >= lp.super_support_frac) {
    set(msg::kSuperGround, g);
  } else if (g >= lp.ground_min_frac) {
    set(msg::kGround, g);
  } else if (hillside || low_vegetation) {
    set(msg::kGround, 1.0 - o);  // the moments vouch for points the plane did not claim
  }
}

Status StereoSupervisor::label_windows(const WindowRect* rects, int n, float source_px_per_unit, WindowLabel* out,
                                       Error* err) const {
  if (!ready_) return fail(err, Status::kInvalidArgument, "stereo supervisor: not initialised");
  if (n < 0 || (n > 0 && (rects == nullptr || out == nullptr))) {
    return fail(err, Status::kInvalidArgument, "stereo supervisor: bad window arrays (n = %d)", n);
  }
  if (!(source_px_per_unit > 0) || !std::isfinite(source_px_per_unit)) {
    return fail(err, Status::kInvalidArgument, "stereo supervisor: window scale %g is not positive",
                source_px_per_unit);
  }
  for (int k = 0; k < n; ++k) label_one(rects[k], source_px_per_unit, &out[k]);
  return Status::kOk;
}

int tile_windows(int width, int height, int win_w, int win_h, WindowRect* out, int cap) {
  if (width <= 0 || height <= 0 || win_w <= 0 || win_h <= 0 || cap <= 0 || out == nullptr) return 0;
  int n = 0;
  for (int y = 0; y < height && n < cap; y += win_h) {
    for (int x = 0; x < width && n < cap; x += win_w) {
      out[n].x = static_cast<float>(x);
      out[n].y = static_cast<float>(y);
      out[n].w = static_cast<float>(x + win_w <= width ? win_w : width - x);
      out[n].h = static_cast<float>(y + win_h <= height ? win_h : height - y);
      ++n;
    }
  }
  return n;
}

}  // namespace lagr::stereo
