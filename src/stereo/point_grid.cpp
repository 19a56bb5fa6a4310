#include "stereo/point_grid.h"

#include <cmath>

#include "stereo/stereo_matcher.h"

namespace lagr::stereo {

namespace {
constexpr int kMaxStridePx = 16;
}  // namespace

Status PointGrid::init(const StereoCameraModel& model, const PointGridParams& params, Error* err) {
  if (ready_) return fail(err, Status::kInvalidArgument, "point grid: already initialised");
  if (params.stride_px < 1 || params.stride_px > kMaxStridePx) {
    return fail(err, Status::kInvalidArgument, "point grid: stride_px %d outside 1..%d", params.stride_px,
                kMaxStridePx);
  }
  if (!(params.min_range_m >= 0) || !(params.max_range_m > params.min_range_m) || !std::isfinite(params.max_range_m)) {
    return fail(err, Status::kInvalidArgument, "point grid: range [%g, %g] m is not an interval", params.min_range_m,
                params.max_range_m);
  }
  const StereoCalib& c = model.calib();
  if (c.width_px <= 0 || c.height_px <= 0)
    return fail(err, Status::kInvalidArgument, "point grid: camera model not initialised");
  params_ = params;
  width_ = c.width_px;
  height_ = c.height_px;
  cols_ = (width_ - params.stride_px / 2 + params.stride_px - 1) / params.stride_px;
  rows_ = (height_ - params.stride_px / 2 + params.stride_px - 1) / params.stride_px;
  const size_t cells = static_cast<size_t>(cols_) * rows_;
  const size_t bytes = (3 * static_cast<size_t>(width_ + height_) + 3 * cells) * sizeof(float) + cells +
                       6 * (kRowPadBytes + kImageAlignBytes);
  Status s = pool_.init(bytes, err);
  void* p[6] = {};
  if (s == Status::kOk) s = pool_.alloc_raw(3 * width_ * sizeof(float), &p[0], err);
  if (s == Status::kOk) s = pool_.alloc_raw(3 * height_ * sizeof(float), &p[1], err);
  for (int k = 2; k < 5 && s == Status::kOk; ++k) s = pool_.alloc_raw(cells * sizeof(float), &p[k], err);
  if (s == Status::kOk) s = pool_.alloc_raw(cells, &p[5], err);
  if (s != Status::kOk) return s;
  col_dir_ = static_cast<float*>(p[0]);
  row_dir_ = static_cast<float*>(p[1]);
  x_ = static_cast<float*>(p[2]);
  y_ = static_cast<float*>(p[3]);
  z_ = static_cast<float*>(p[4]);
  valid_ = static_cast<uint8_t*>(p[5]);
  set_rays(model);
  ready_ = true;
  return Status::kOk;
}

Status PointGrid::set_camera(const StereoCameraModel& model, Error* err) {
  if (!ready_) return fail(err, Status::kInvalidArgument, "point grid: not initialised");
  const StereoCalib& c = model.calib();
  if (c.width_px != width_ || c.height_px != height_) {
    return fail(err, Status::kInvalidArgument, "point grid: a %dx%d camera for a grid of %dx%d", c.width_px, c.height_px,
                width_, height_);
  }
  set_rays(model);
  return Status::kOk;
}

void PointGrid::set_rays(const StereoCameraModel& model) {
  const StereoCalib& c = model.calib();
  fb_ = c.fx_px * c.baseline_m;
  // ray(u, v) = R * ((u - cx) / fx, (v - cy) / fy, 1) splits into a column and a row term.
  const Eigen::Matrix3d R = model.T_vehicle_from_camera().linear();
  for (int u = 0; u < width_; ++u) {
    const Eigen::Vector3d d = R.col(0) * ((u - c.cx_px) / c.fx_px);
    for (int k = 0; k < 3; ++k) col_dir_[3 * u + k] = static_cast<float>(d[k]);
  }
  for (int v = 0; v < height_; ++v) {
    const Eigen::Vector3d d = R.col(1) * ((v - c.cy_px) / c.fy_px) + R.col(2);
    for (int k = 0; k < 3; ++k) row_dir_[3 * v + k] = static_cast<float>(d[k]);
  }
  const Eigen::Vector3d t = model.T_vehicle_from_camera().translation();
  for (int k = 0; k < 3; ++k) origin_[k] = static_cast<float>(t[k]);
}

Status PointGrid::check_input(ConstImageU16 img, const char* what, Error* err) const {
  if (!ready_) return fail(err, Status::kInvalidArgument, "point grid: not initialised");
  if (img.empty() || img.channels != 1) {
    return fail(err, Status::kInvalidArgument, "point grid: the %s map is empty or not 1 channel", what);
  }
  if (img.width != width_ || img.height != height_) {
    return fail(err, Status::kInvalidArgument, "point grid: the %s map is %dx%d but the calibration is %dx%d", what,
                img.width, img.height, width_, height_);
  }
  return Status::kOk;
}

template <typename DepthOf>
void PointGrid::fill(ConstImageU16 src, DepthOf depth_of) {
  const float min_r2 = static_cast<float>(params_.min_range_m * params_.min_range_m);
  const float max_r2 = static_cast<float>(params_.max_range_m * params_.max_range_m);
  int valid = 0, measured = 0;
  for (int j = 0; j < rows_; ++j) {
    const int v = pixel_v(j);
    const uint16_t* row = src.row(v);
    const float* rd = row_dir_ + 3 * v;
    const int base = j * cols_;
    for (int i = 0; i < cols_; ++i) {
      const int u = pixel_u(i);
      const int k = base + i;
      const uint16_t raw = row[u];
      if (raw == 0) {
        valid_[k] = 0;
        continue;
      }
      ++measured;
      const float depth_m = depth_of(raw);
      const float* cd = col_dir_ + 3 * u;
      const float px = origin_[0] + depth_m * (cd[0] + rd[0]);
      const float py = origin_[1] + depth_m * (cd[1] + rd[1]);
      const float pz = origin_[2] + depth_m * (cd[2] + rd[2]);
      const float r2 = px * px + py * py;
      const uint8_t ok = r2 >= min_r2 && r2 <= max_r2;
      x_[k] = px;
      y_[k] = py;
      z_[k] = pz;
      valid_[k] = ok;
      valid += ok;
    }
  }
  valid_count_ = valid;
  measured_count_ = measured;
}

Status PointGrid::from_disparity(ConstImageU16 disparity_q8, Error* err) {
  const Status s = check_input(disparity_q8, "disparity", err);
  if (s != Status::kOk) return s;
  const float fb_q8 = static_cast<float>(fb_ * kDisparityScale);
  fill(disparity_q8, [fb_q8](uint16_t d_q8) { return fb_q8 / static_cast<float>(d_q8); });
  return Status::kOk;
}

Status PointGrid::from_depth(ConstImageU16 depth, double metres_per_unit, Error* err) {
  const Status s = check_input(depth, "depth", err);
  if (s != Status::kOk) return s;
  if (!(metres_per_unit > 0) || !std::isfinite(metres_per_unit)) {
    return fail(err, Status::kInvalidArgument, "point grid: depth scale %g m per unit is not positive",
                metres_per_unit);
  }
  const float scale = static_cast<float>(metres_per_unit);
  fill(depth, [scale](uint16_t raw) { return scale * static_cast<float>(raw); });
  return Status::kOk;
}

}  // namespace lagr::stereo
