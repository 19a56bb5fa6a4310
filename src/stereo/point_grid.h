// The frame's 3-D points on a subsampled pixel grid: the stereo supervisor's point source.
//
// Cell (i, j) holds the point seen at left pixel (i * stride + stride / 2, j * stride + stride / 2),
// in the vehicle frame of the calibration (core/camera_model.h). Points come from a disparity map
// (u16, disparity x 256, 0 = invalid: stereo/stereo_matcher.h) or from a metric depth map (u16,
// depth along the optical axis = value * metres_per_unit, 0 = no depth: LiDAR depth such as ORFD's).
// A cell is valid when its pixel has a measurement whose ground range hypot(x, y) lies in
// [min_range_m, max_range_m]: past ~12 m the paper's stereo is too noisy to supervise.
//
// Memory: init() sizes every buffer for the calibration's image size; the from_* calls never
// touch the heap. Not thread-safe.
#pragma once

#include <cstdint>

#include "core/camera_model.h"
#include "core/image.h"
#include "core/status.h"

namespace lagr::stereo {

struct PointGridParams {
  int stride_px = 2;          // one point per stride x stride pixels, 1..16
  double min_range_m = 0.5;   // nearer points are the robot itself or matching noise
  double max_range_m = 12.0;  // the paper's reliable stereo range
};

class PointGrid {
 public:
  PointGrid() = default;
  PointGrid(const PointGrid&) = delete;
  PointGrid& operator=(const PointGrid&) = delete;

  // @retval kOk, kInvalidArgument (bad params, already initialised), kOutOfMemory
  Status init(const StereoCameraModel& model, const PointGridParams& params, Error* err);
  // Another camera of the same image size (a second head sharing this grid's buffers): its rays
  // from now on. No heap.
  // @retval kOk, kInvalidArgument (not initialised, another image size)
  Status set_camera(const StereoCameraModel& model, Error* err);

  // disparity_q8: 1 channel, the calibration's size.
  // @retval kOk (valid_count() may be 0), kInvalidArgument (size or channels differ, not initialised)
  Status from_disparity(ConstImageU16 disparity_q8, Error* err);
  // depth: 1 channel, the calibration's size; metres_per_unit > 0 (ORFD: 1 / 256).
  // @retval kOk, kInvalidArgument
  Status from_depth(ConstImageU16 depth, double metres_per_unit, Error* err);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  int stride_px() const { return params_.stride_px; }
  int cell_count() const { return cols_ * rows_; }
  // Pixel sampled by cell (i, j).
  int pixel_u(int i) const { return i * params_.stride_px + params_.stride_px / 2; }
  int pixel_v(int j) const { return j * params_.stride_px + params_.stride_px / 2; }

  // Row-major cells; x, y, z in metres, vehicle frame; meaningful only where valid[k] != 0.
  const float* x() const { return x_; }
  const float* y() const { return y_; }
  const float* z() const { return z_; }
  const uint8_t* valid() const { return valid_; }
  int valid_count() const { return valid_count_; }
  // Cells whose pixel had any measurement (before the range limits).
  int measured_count() const { return measured_count_; }

 private:
  template <typename DepthOf>
  void fill(ConstImageU16 src, DepthOf depth_of);
  void set_rays(const StereoCameraModel& model);
  Status check_input(ConstImageU16 img, const char* what, Error* err) const;

  ImagePool pool_;
  PointGridParams params_;
  int width_ = 0, height_ = 0, cols_ = 0, rows_ = 0;
  double fb_ = 0;  // fx * baseline: depth = fb_ / disparity
  bool ready_ = false;
  // The vehicle-frame ray of pixel (u, v) is col_dir_[u] + row_dir_[v] (camera-frame ray with z = 1,
  // rotated): a point is origin_ + depth * ray. 3 floats per entry.
  float* col_dir_ = nullptr;
  float* row_dir_ = nullptr;
  float origin_[3] = {};
  float* x_ = nullptr;
  float* y_ = nullptr;
  float* z_ = nullptr;
  uint8_t* valid_ = nullptr;
  int valid_count_ = 0;
  int measured_count_ = 0;
};

}  // namespace lagr::stereo
