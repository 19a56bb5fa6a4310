#include "longrange/distance_pyramid.h"

#include <cmath>
#include <cstdio>

namespace lagr::longrange {

namespace {

// Band columns: the largest 4 n + 5 that fits, so conv1's pool and conv2 leave no partial window.
int band_width_for(double source_width_px, double scale) {
  const int w = static_cast<int>(std::floor(source_width_px / scale));
  if (w < kWindowCols) return 0;
  return (w - 5) / kWindowStride * kWindowStride + 5;
}

}  // namespace

Status DistancePyramid::init(const StereoCalib& calib, const PyramidParams& p, ImagePool* pool, Error* err,
                             const DistancePyramid* sat_from) {
  if (ready_) return fail(err, Status::kInvalidArgument, "pyramid: init called twice");
  Status s = validate_stereo_calib(calib, err);
  if (s != Status::kOk) return s;
  if (p.bands < 2 || p.bands > kMaxPyramidBands) {
    return fail(err, Status::kInvalidArgument, "pyramid: %d bands (2..%d)", p.bands, kMaxPyramidBands);
  }
  if (!(p.near_m > 0.1) || !(p.far_m > p.near_m) || !(p.far_m < 10000)) {
    return fail(err, Status::kInvalidArgument, "pyramid: distances %g .. %g m (need 0.1 < near < far < 10 km)",
                p.near_m, p.far_m);
  }
  if (!(p.near_scale >= 1) || !(p.near_scale <= 64) || !(p.reference_focal_px > 0)) {
    return fail(err, Status::kInvalidArgument, "pyramid: near scale %g (1..64), reference focal %g px",
                p.near_scale, p.reference_focal_px);
  }
  if (p.margin_rows < 0 || p.margin_rows > 16) {
    return fail(err, Status::kInvalidArgument, "pyramid: %d margin rows (0..16)", p.margin_rows);
  }
  params_ = p;
  calib_ = calib;
  const double focal_ratio = calib.fy_px / p.reference_focal_px;
  int total = 0;
  for (int k = 0; k < p.bands; ++k) {
    const double t = static_cast<double>(k) / (p.bands - 1);
    BandLayout& b = band_[k];
    b.near_m = p.near_m * std::pow(p.far_m / p.near_m, t);
    b.scale = std::pow(p.near_scale, 1.0 - t) * focal_ratio;
    if (b.scale < 1.0) b.scale = 1.0;  // never upsample: a short lens keeps its full resolution
    b.width = band_width_for(calib.width_px, b.scale);
    if (b.width == 0) {
      return fail(err, Status::kInvalidArgument, "pyramid: band %d at scale %.2f is narrower than a %d-px window",
                  k, b.scale, kWindowCols);
    }
    b.windows = (b.width - 5) / kWindowStride - 4;
    b.first_window = total;
    b.left_col_px = 0.5 * (calib.width_px - b.width * b.scale);
    total += b.windows;
  }
  const int rows = band_rows();
  int max_width = 0;
  for (int k = 0; k < p.bands; ++k) {
    const int w = band_[k].width;
    max_width = w > max_width ? w : max_width;
    if ((s = features::alloc_planar(*pool, 3, rows, w, &raw_[k], err)) != Status::kOk ||
        (s = features::alloc_planar(*pool, 3, rows, w, &norm_[k], err)) != Status::kOk ||
        (s = features::alloc_planar(*pool, 1, rows, w, &coverage_[k], err)) != Status::kOk) {
      return s;
    }
  }
  if ((s = normalizer_.init(*pool, max_width, rows, p.norm, err)) != Status::kOk) return s;
  if (static_cast<double>(calib.width_px) * calib.height_px > kMaxSatPixels) {
    return fail(err, Status::kInvalidArgument, "pyramid: %dx%d image is over %.0f pixels", calib.width_px,
                calib.height_px, kMaxSatPixels);
  }
  void* mem = nullptr;
  if (sat_from != nullptr) {
    if (sat_from->sat_ == nullptr || sat_from->calib_.width_px != calib.width_px ||
        sat_from->calib_.height_px != calib.height_px) {
      return fail(err, Status::kInvalidArgument, "pyramid: cannot share the summed-area table of a %dx%d pyramid",
                  sat_from->calib_.width_px, sat_from->calib_.height_px);
    }
    sat_ = sat_from->sat_;  // build_sat() rewrites all of it before any read
  } else {
    if ((s = pool->alloc_raw(sizeof(uint32_t) * 3 * (calib.width_px + 1) * (calib.height_px + 1), &mem, err)) !=
        Status::kOk) {
      return s;
    }
    sat_ = static_cast<uint32_t*>(mem);
  }
  if ((s = pool->alloc_raw(sizeof(PyramidWindow) * total, &mem, err)) != Status::kOk) return s;
  windows_ = static_cast<PyramidWindow*>(mem);
  window_count_ = total;
  for (int k = 0; k < p.bands; ++k) {
    for (int i = 0; i < band_[k].windows; ++i) {
      windows_[band_[k].first_window + i].band = static_cast<uint8_t>(k);
      windows_[band_[k].first_window + i].index = static_cast<uint16_t>(i);
    }
  }
  ready_ = true;
  return Status::kOk;
}

features::ConstPlanarF32 DistancePyramid::core_input(int k) const {
  features::ConstPlanarF32 p = norm_[k];
  p.data += params_.margin_rows * p.row_stride;
  p.height = kWindowRows;
  return p;
}

Status DistancePyramid::place(const LevelledView& view, Error* err) {
  if (!ready_) return fail(err, Status::kInvalidArgument, "pyramid: not initialised");
  const StereoCalib& c = view.model().calib();
  if (c.width_px != calib_.width_px || c.height_px != calib_.height_px) {
    return fail(err, Status::kInvalidArgument, "pyramid: view of a %dx%d camera, pyramid made for %dx%d", c.width_px,
                c.height_px, calib_.width_px, calib_.height_px);
  }
  const double horizon = view.horizon_row_px();
  for (int k = 0; k < params_.bands; ++k) {
    BandLayout& b = band_[k];
    b.bottom_row_px = view.row_of_distance(b.near_m);
    b.top_row_px = b.bottom_row_px - kWindowRows * b.scale;
    b.far_m = view.distance_of_row(b.top_row_px);
    // The window's ground point: its centre row's, but no farther than the next band's edge
    // distance (a centre above the horizon, or far up a band that reaches it, says nothing
    // about where the window's content stands).
    const double ratio = std::pow(params_.far_m / params_.near_m, 1.0 / (params_.bands - 1));
    const double centre_row = 0.5 * (b.bottom_row_px + b.top_row_px);
    const double limit_row = view.row_of_distance(b.near_m * ratio);
    const double ground_row = (centre_row > horizon && centre_row >= limit_row) ? centre_row : limit_row;
    for (int i = 0; i < b.windows; ++i) {
      PyramidWindow& w = windows_[b.first_window + i];
      const double u0 = b.left_col_px + kWindowStride * i * b.scale;
      const double u1 = u0 + kWindowCols * b.scale;
      double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
      const double us[2] = {u0, u1}, vs[2] = {b.top_row_px, b.bottom_row_px};
      for (double u : us) {
        for (double v : vs) {
          double su, sv;
          view.source_from_levelled(u, v, &su, &sv);
          x0 = su < x0 ? su : x0, x1 = su > x1 ? su : x1;
          y0 = sv < y0 ? sv : y0, y1 = sv > y1 ? sv : y1;
        }
      }
      // Coverage: the share of a grid of points over the footprint that lands in the image.
      constexpr int kCovRows = 6, kCovCols = 12;
      int inside = 0;
      for (int a = 0; a < kCovRows; ++a) {
        for (int e = 0; e < kCovCols; ++e) {
          double su, sv;
          view.source_from_levelled(u0 + (e + 0.5) * (u1 - u0) / kCovCols,
                                    b.top_row_px + (a + 0.5) * (b.bottom_row_px - b.top_row_px) / kCovRows, &su, &sv);
          inside += (su >= -0.5 && su <= c.width_px - 0.5 && sv >= -0.5 && sv <= c.height_px - 0.5) ? 1 : 0;
        }
      }
      w.coverage = static_cast<float>(inside) / (kCovRows * kCovCols);
      w.src_x0 = static_cast<float>(x0), w.src_y0 = static_cast<float>(y0);
      w.src_x1 = static_cast<float>(x1), w.src_y1 = static_cast<float>(y1);
      Eigen::Vector3d p;
      w.on_ground = view.ground_from_levelled(0.5 * (u0 + u1), ground_row, &p);
      if (w.on_ground) {
        w.x_m = static_cast<float>(p.x());
        w.y_m = static_cast<float>(p.y());
        w.range_m = static_cast<float>(std::hypot(p.x(), p.y()));
        w.bearing_rad = static_cast<float>(std::atan2(p.y(), p.x()));
      } else {
        w.x_m = w.y_m = w.range_m = w.bearing_rad = 0;
      }
    }
  }
  placed_ = true;
  placed_H_ = view.source_from_levelled();
  placed_normal_ = view.normal();
  placed_offset_m_ = view.offset_m();
  placed_model_ = &view.model();
  return Status::kOk;
}

bool DistancePyramid::placed_on(const LevelledView& view) const {
  return placed_ && placed_model_ == &view.model() && placed_H_ == view.source_from_levelled() &&
         placed_normal_ == view.normal() && placed_offset_m_ == view.offset_m();
}

// The summed-area table of the RGB source: sat_[(y * (W + 1) + x) * 3 + c] is the sum of channel c
// over pixels [0, x) x [0, y). Sums of 8-bit samples over at most 16384^2 / 4 pixels fit in 32 bits
// for the image sizes we take (kMaxSatPixels).
void DistancePyramid::build_sat(ConstImageU8 rgb) {
  const int w1 = rgb.width + 1;
  for (int x = 0; x < w1 * 3; ++x) sat_[x] = 0;
  for (int y = 0; y < rgb.height; ++y) {
    const uint8_t* src = rgb.row(y);
    const uint32_t* above = sat_ + static_cast<size_t>(y) * w1 * 3;
    uint32_t* row = sat_ + static_cast<size_t>(y + 1) * w1 * 3;
    uint32_t r = 0, g = 0, b = 0;
    row[0] = row[1] = row[2] = 0;
    for (int x = 0; x < rgb.width; ++x) {
      r += src[3 * x], g += src[3 * x + 1], b += src[3 * x + 2];
      row[3 * (x + 1)] = above[3 * (x + 1)] + r;
      row[3 * (x + 1) + 1] = above[3 * (x + 1) + 1] + g;
      row[3 * (x + 1) + 2] = above[3 * (x + 1) + 2] + b;
    }
  }
}

// Area resampling of one band: every band pixel is the mean colour over its s x s footprint,
// centred where the levelled pixel's centre falls in the source (the rows follow the horizon
// through the view's rotation), read from the summed-area table (so the cost does not grow with
// the scale); the mean colour then becomes Y, U, V (a linear map, so this equals resampling Y, U,
// V). The box is upright in the source: for rolls of a few degrees it differs from the rotated
// footprint by under sin(roll) of its side. The part of a box outside the image is dropped (the
// mean is over the part inside; coverage says how much that was); a box wholly outside takes the
// nearest edge pixel, so the normalisation sees no false edge there.
//
// The box integral is the summed-area table read bilinearly at its four corners: the exact
// integral of the image taken as constant over each pixel's square. Written out, with the table
// S at integer corners, columns ix0, ix1 (fractions fx0, fx1) and rows iy0, iy1 (fy0, fy1):
//   sum = sum_r w_r [A_r + fx1 B1_r - fx0 B0_r],   r in {iy0, iy0 + 1, iy1, iy1 + 1},
//   A_r = S[r][ix1] - S[r][ix0],  B1_r = S[r][ix1 + 1] - S[r][ix1],  B0_r = S[r][ix0 + 1] - S[r][ix0],
//   w = {-(1 - fy0), -fy0, 1 - fy1, fy1}.
// The weights sum to 0, so each term is taken relative to row iy0's: the integer differences are
// then sums over boxes and strips no larger than the footprint plus a pixel, exact in 32 bits, and
// float arithmetic on them loses nothing that matters (all the table's big numbers cancel first).
void DistancePyramid::resample_band(int k, const LevelledView& view) {
  const BandLayout& b = band_[k];
  const features::PlanarF32& raw = raw_[k];
  const features::PlanarF32& cov = coverage_[k];
  const Eigen::Matrix3d& H = view.source_from_levelled();
  const int Wi = calib_.width_px, Hi = calib_.height_px;
  const double W = Wi, Hh = Hi;
  const double half = 0.5 * b.scale, area = b.scale * b.scale;
  const size_t row_stride = static_cast<size_t>(Wi + 1) * 3;
  const int rows = band_rows();
  for (int r = 0; r < rows; ++r) {
    const double v = b.top_row_px + (r - params_.margin_rows + 0.5) * b.scale;
    float* py = raw.data + r * raw.row_stride;
    float* pu = py + raw.map_stride;
    float* pv = pu + raw.map_stride;
    float* pc = cov.data + r * cov.row_stride;
    // The source point moves linearly with u in the homography's numerator and denominator; for
    // a roll about the optical axis (the levelled view's only rotation) the denominator is 1.
    const double nx0 = H(0, 1) * v + H(0, 2), ny0 = H(1, 1) * v + H(1, 2), nz0 = H(2, 1) * v + H(2, 2);
    const bool affine = H(2, 0) == 0.0 && nz0 == 1.0;
    for (int c = 0; c < b.width; ++c) {
      const double u = b.left_col_px + (c + 0.5) * b.scale;
      // Source coordinates with pixel i spanning [i, i + 1).
      double sx = H(0, 0) * u + nx0, sy = H(1, 0) * u + ny0;
      if (!affine) {
        const double hz = H(2, 0) * u + nz0;
        sx /= hz, sy /= hz;
      }
      sx += 0.5, sy += 0.5;
      double x0 = sx - half, x1 = sx + half, y0 = sy - half, y1 = sy + half;
      x0 = x0 < 0 ? 0 : (x0 > W ? W : x0), x1 = x1 < 0 ? 0 : (x1 > W ? W : x1);
      y0 = y0 < 0 ? 0 : (y0 > Hh ? Hh : y0), y1 = y1 < 0 ? 0 : (y1 > Hh ? Hh : y1);
      const double inside = (x1 - x0) * (y1 - y0);
      if (inside < 1e-3) {  // wholly outside: the nearest edge pixel
        const double cx = sx < 0.5 ? 0.5 : (sx > W - 0.5 ? W - 0.5 : sx);
        const double cy = sy < 0.5 ? 0.5 : (sy > Hh - 0.5 ? Hh - 0.5 : sy);
        x0 = cx - 0.5, x1 = cx + 0.5, y0 = cy - 0.5, y1 = cy + 0.5;
      }
      int ix0 = static_cast<int>(x0), ix1 = static_cast<int>(x1), iy0 = static_cast<int>(y0), iy1 = static_cast<int>(y1);
      ix0 = ix0 >= Wi ? Wi - 1 : ix0, ix1 = ix1 >= Wi ? Wi - 1 : ix1;
      iy0 = iy0 >= Hi ? Hi - 1 : iy0, iy1 = iy1 >= Hi ? Hi - 1 : iy1;
      const float fx0 = static_cast<float>(x0 - ix0), fx1 = static_cast<float>(x1 - ix1);
      const float fy0 = static_cast<float>(y0 - iy0), fy1 = static_cast<float>(y1 - iy1);
      const uint32_t* r0 = sat_ + iy0 * row_stride;
      const uint32_t* r1 = r0 + row_stride;
      const uint32_t* r2 = sat_ + iy1 * row_stride;
      const uint32_t* r3 = r2 + row_stride;
      const int a0 = 3 * ix0, a1 = 3 * ix1;
      float mean[3];
      const float inv = static_cast<float>(1.0 / ((x1 - x0) * (y1 - y0)));
      for (int ch = 0; ch < 3; ++ch) {
        // Per row: A (between the columns), B1 and B0 (the strips right of each column), each
        // relative to row iy0's (unsigned wrap-around makes the differences exact).
        const int32_t A0 = static_cast<int32_t>(r0[a1 + ch] - r0[a0 + ch]);
        const int32_t B10 = static_cast<int32_t>(r0[a1 + 3 + ch] - r0[a1 + ch]);
        const int32_t B00 = static_cast<int32_t>(r0[a0 + 3 + ch] - r0[a0 + ch]);
        const uint32_t* rr[3] = {r1, r2, r3};
        float d[3][3];  // rows iy0 + 1, iy1, iy1 + 1 minus row iy0: A, B1, B0
        for (int q = 0; q < 3; ++q) {
          const uint32_t* R = rr[q];
          d[q][0] = static_cast<float>(static_cast<int32_t>(R[a1 + ch] - R[a0 + ch]) - A0);
          d[q][1] = static_cast<float>(static_cast<int32_t>(R[a1 + 3 + ch] - R[a1 + ch]) - B10);
          d[q][2] = static_cast<float>(static_cast<int32_t>(R[a0 + 3 + ch] - R[a0 + ch]) - B00);
        }
        // sum = (1 - fy1) D(iy1) + fy1 D(iy1 + 1) - fy0 D(iy0 + 1), D relative to row iy0.
        float sum = 0;
        const float w[3] = {-fy0, 1.0f - fy1, fy1};
        for (int q = 0; q < 3; ++q) sum += w[q] * (d[q][0] + fx1 * d[q][1] - fx0 * d[q][2]);
        mean[ch] = sum * inv;
      }
      const float R = mean[0], G = mean[1], B = mean[2];
      const float Y = 0.299f * R + 0.587f * G + 0.114f * B;
      py[c] = Y;
      pu[c] = 0.492f * (B - Y);
      pv[c] = 0.877f * (R - Y);
      pc[c] = static_cast<float>(inside < 1e-3 ? 0.0 : inside / area);
    }
  }
}

Status DistancePyramid::build(ConstImageU8 rgb, const LevelledView& view, Error* err) {
  if (!ready_) return fail(err, Status::kInvalidArgument, "pyramid: not initialised");
  if (rgb.empty() || rgb.channels != 3 || rgb.width != calib_.width_px || rgb.height != calib_.height_px) {
    return fail(err, Status::kInvalidArgument, "pyramid: image %dx%d with %d channels (need %dx%d RGB)", rgb.width,
                rgb.height, rgb.channels, calib_.width_px, calib_.height_px);
  }
  // The frame's user usually placed the windows on this very view already (to label them).
  Status s = placed_on(view) ? Status::kOk : place(view, err);
  if (s != Status::kOk) return s;
  build_sat(rgb);
  for (int k = 0; k < params_.bands; ++k) {
    resample_band(k, view);
    if ((s = normalizer_.run(raw_[k], norm_[k], err)) != Status::kOk) return s;
  }
  return Status::kOk;
}

int DistancePyramid::format_table(char* buf, int cap) const {
  int len = snprintf(buf, cap, "band  near_m   far_m   scale  rows_src  width  windows  bottom_row  top_row\n");
  for (int k = 0; k < params_.bands && len >= 0 && len < cap; ++k) {
    const BandLayout& b = band_[k];
    char far[16];
    if (std::isfinite(b.far_m)) {
      snprintf(far, sizeof far, "%7.2f", b.far_m);
    } else {
      snprintf(far, sizeof far, "%7s", "inf");
    }
    len += snprintf(buf + len, cap - len, "%4d  %6.2f  %s  %6.3f  %8.1f  %5d  %7d  %10.2f  %7.2f\n", k, b.near_m, far,
                    b.scale, kWindowRows * b.scale, b.width, b.windows, b.bottom_row_px, b.top_row_px);
  }
  return (len >= 0 && len < cap) ? len : -1;
}

}  // namespace lagr::longrange
