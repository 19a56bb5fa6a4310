// The stereo supervisor: turns a frame's stereo (or depth) points into the five visual categories
// the long-range learner trains on (Hadsell et al., IROS 2008 / JFR 2009, "stereo supervisor").
//
// Per frame (process_disparity / process_depth):
//   1. points on a subsampled pixel grid, vehicle frame (stereo/point_grid.h);
//   2. up to 4 ground planes: Hough seed, PCA refit, remove and repeat (stereo/ground_plane.h);
//   3. every point gets its height above the plane that claims it (the nearest of the planes whose
//      inlier footprint, grown by plane_margin_m, covers it; the first plane always may) and a class:
//        ground    |h| <= ground_max_m
//        obstacle   h >= obstacle_min_m
//        unsure     anything else (between the two, or far below the plane: a ditch or a mismatch);
//   4. obstacle points are dropped onto their plane (p - h n) and re-projected: where they land is
//      the obstacle's foot in the image (the footline), found even where the foot itself is hidden;
//   5. integral images of the per-cell counts and moments, so any window costs O(1).
//
// Per window (label_windows), from the counts of its cells:
//   unlabelled      fewer than min_support_frac of its cells (or min_points) have a point: stereo
//                   does not support a label there (sky, textureless, too far); also when the
//                   points are mostly `unsure` (neither rule below can claim them);
//   moments filter  first and second moments of the heights (the paper's): mean < hill_mean_max_m
//                   with variance < hill_var_max_m2 is a hillside the planes missed, provided the
//                   heights spread no more than a hill_max_slope_deg slope over the points' spread
//                   in ground range (var_h <= tan^2(slope) var_r: a vertical face, whose range
//                   hardly varies, is not a hillside however flat its heights look in a small
//                   window); |mean| < grass_mean_max_m with variance < grass_var_max_m2 is low
//                   vegetation; both are traversable, so their points count as ground;
//   super-obstacle  obstacle share >= super_obstacle_min_frac and support >= super_support_frac;
//   footline        the feet are centred in the window: its middle half of rows holds at least
//                   foot_centred_frac of the window's feet, and at least foot_min_points and
//                   foot_min_per_cell per cell of that band; the window holds ground
//                   (>= footline_min_ground_frac) and obstacle (>= footline_min_obstacle_frac; 0 by
//                   default: the lowest obstacle_min_m of a thing is never an obstacle point, so a
//                   small window centred on a near foot often holds none) but is not mostly
//                   obstacle (< footline_max_obstacle_frac: that is an obstacle window);
//   obstacle        obstacle share >= obstacle_min_frac (an obstacle seen, not filling the window);
//   super-ground    ground share >= super_ground_min_frac, no obstacle point, support >=
//                   super_support_frac (only ground seen, densely);
//   ground          ground share >= ground_min_frac (ground with other things, or sparser);
// tested in that order. Confidence is support x the share of points that agree with the label.
// The paper gives the moments filter's 0.5 m mean; the other thresholds are ours, chosen on the
// simulated courses and the real frames in test/stereo (see the README).
//
// Memory: init() sizes everything for the calibration's image size; the per-frame calls never
// touch the heap. Time is an input: the caller stamps the frame (t_us). Not thread-safe.
#pragma once

#include <cstdint>

#include "core/camera_model.h"
#include "core/image.h"
#include "core/status.h"
#include "msg/terrain.h"
#include "stereo/ground_geometry.h"
#include "stereo/ground_plane.h"
#include "stereo/point_grid.h"

namespace lagr::stereo {

struct LabelParams {
  // Point classes (heights above the claiming plane, metres).
  double ground_max_m = 0.20;
  double obstacle_min_m = 0.30;
  double plane_margin_m = 2.0;  // a second plane claims points this far beyond its inliers' extent
  // Moments filter (paper: mean under 0.5 m with very low variance is a hillside; very low mean
  // with a higher variance is tall grass). Heights are clamped to +-moment_clamp_m first.
  double hill_mean_max_m = 0.5;
  double hill_var_max_m2 = 0.003;    // sd ~5 cm: flat enough to be a surface, not a thing
  double hill_max_slope_deg = 25.0;  // steepest hillside relative to the plane
  double grass_mean_max_m = 0.10;
  double grass_var_max_m2 = 0.010;  // sd ~10 cm
  double moment_clamp_m = 2.0;
  // Support.
  double min_support_frac = 0.30;  // share of a window's cells with a point
  int min_points = 6;
  double super_support_frac = 0.60;
  // Shares of the window's points.
  double super_ground_min_frac = 0.97;
  double ground_min_frac = 0.50;
  double obstacle_min_frac = 0.15;
  double super_obstacle_min_frac = 0.90;
  int foot_min_points = 4;
  double foot_min_per_cell = 1.0;  // feet per cell of the central band: obstacles, not strays
  double foot_centred_frac = 0.6;
  double footline_max_obstacle_frac = 0.5;
  double footline_min_ground_frac = 0.10;
  double footline_min_obstacle_frac = 0.0;
};

struct SupervisorParams {
  PointGridParams grid;
  PlaneFitParams planes;
  LabelParams labels;
};

// A window in the caller's image: source pixels [x * scale, (x + w) * scale) x [y * scale,
// (y + h) * scale), scale being label_windows' source_px_per_unit.
struct WindowRect {
  float x = 0, y = 0, w = 0, h = 0;
};

struct WindowLabel {
  uint8_t label = msg::kUnlabelled;  // msg::TerrainClass or msg::kUnlabelled
  float confidence = 0;              // 0..1
  // Where the window lies on the ground, vehicle frame: the mean of its points dropped onto their
  // plane (an obstacle's foot); without points, where its centre ray meets the first plane; NaN
  // when neither exists (e.g. above the horizon with no points).
  float ground_x_m = 0, ground_y_m = 0;
  uint16_t points = 0;      // cells with a point
  uint16_t cells = 0;       // grid cells the window covers
  float mean_height_m = 0;  // moments of the clamped heights
  float height_var_m2 = 0;
};

// Why a frame has no labels.
enum class SupervisorVerdict : uint8_t {
  kOk = 0,
  kNotProcessed,   // no frame yet
  kNoPoints,       // no stereo / depth point within range
  kNoGroundPlane,  // points, but no plane passed the fit's thresholds
};
const char* supervisor_verdict_name(SupervisorVerdict v);

enum PointClass : uint8_t { kPointNone = 0, kPointGround = 1, kPointObstacle = 2, kPointUnsure = 3 };

struct SupervisorFrame {
  uint64_t t_us = 0;
  SupervisorVerdict verdict = SupervisorVerdict::kNotProcessed;
  int points = 0;  // valid grid points
  int plane_count = 0;
  GroundPlane planes[kMaxGroundPlanes];
  PlaneFitStats fit;
  int ground_points = 0, obstacle_points = 0, unsure_points = 0;
};

class StereoSupervisor {
 public:
  StereoSupervisor() = default;
  StereoSupervisor(const StereoSupervisor&) = delete;
  StereoSupervisor& operator=(const StereoSupervisor&) = delete;

  // @retval kOk, kInvalidArgument (calibration or a parameter out of range; the message names
  //         it), kOutOfMemory
  Status init(const StereoCalib& calib, const SupervisorParams& params, Error* err);
  // Another camera of the same image size from now on: two heads take turns with one supervisor
  // and its buffers (nothing of a frame outlives the next). Forgets the last frame. No heap.
  // @retval kOk, kInvalidArgument (not initialised, a bad calibration or another image size)
  Status set_camera(const StereoCalib& calib, Error* err);

  // One frame. disparity_q8 / depth: 1 channel, the calibration's size (see point_grid.h).
  // @retval kOk
  // @retval kNoData  no labels this frame: frame().verdict and err say why (no points in range,
  //                  no ground plane with its figures); every window will be unlabelled
  // @retval kInvalidArgument  wrong size or channels, not initialised
  Status process_disparity(ConstImageU16 disparity_q8, uint64_t t_us, Error* err);
  Status process_depth(ConstImageU16 depth, double metres_per_unit, uint64_t t_us, Error* err);

  // Labels n windows (see WindowRect) of the last frame into out[0..n). Windows may overlap and
  // reach outside the image (the part outside counts as cells without points).
  // @retval kOk, kInvalidArgument (n < 0, null arrays, source_px_per_unit <= 0, not initialised)
  Status label_windows(const WindowRect* rects, int n, float source_px_per_unit, WindowLabel* out, Error* err) const;

  const SupervisorFrame& frame() const { return frame_; }
  const StereoCameraModel& model() const { return model_; }
  const PointGrid& grid() const { return grid_; }
  // Per grid cell (row-major, grid().cols() x rows()): PointClass and height above the claiming
  // plane (m; 0 where there is no point).
  const uint8_t* cell_class() const { return cell_class_; }
  const float* cell_height_m() const { return cell_height_; }
  // Per grid cell: the index of the plane that claims the point (0 where there is none).
  const uint8_t* cell_plane() const { return cell_plane_; }

  // The ground the geometry below uses: the first fitted plane, else the calibration's z = 0.
  const GroundPlane& ground() const;
  bool horizon(Horizon* out) const { return horizon_of_plane(model_, ground(), out); }
  bool ground_from_pixel(double u, double v, GroundPoint* out) const {
    return ground_point_from_pixel(model_, ground(), u, v, out);
  }
  bool pixel_from_ground(double range_m, double bearing_rad, double* u, double* v) const {
    return stereo::pixel_from_ground(model_, ground(), range_m, bearing_rad, u, v);
  }

 private:
  Status finish_frame(uint64_t t_us, Error* err);
  void classify_points();
  void build_integrals();
  void label_one(const WindowRect& r, float scale, WindowLabel* out) const;

  StereoCameraModel model_;
  SupervisorParams params_;
  PointGrid grid_;
  GroundPlaneFitter fitter_;
  ImagePool pool_;
  bool ready_ = false;
  SupervisorFrame frame_;
  GroundPlane calibrated_ground_;
  // Compacted valid points for the fit.
  float* px_ = nullptr;
  float* py_ = nullptr;
  float* pz_ = nullptr;
  // Per cell.
  uint8_t* cell_class_ = nullptr;
  uint8_t* cell_plane_ = nullptr;
  float* cell_height_ = nullptr;
  int32_t* cell_feet_ = nullptr;
  float* cell_foot_x_ = nullptr;
  float* cell_foot_y_ = nullptr;
  // Integral images, (rows + 1) x (cols + 1): counts and sums.
  int32_t* ii_valid_ = nullptr;
  int32_t* ii_ground_ = nullptr;
  int32_t* ii_obstacle_ = nullptr;
  int32_t* ii_feet_ = nullptr;
  double* ii_h_ = nullptr;
  double* ii_h2_ = nullptr;
  double* ii_fx_ = nullptr;
  double* ii_fy_ = nullptr;
  double* ii_r_ = nullptr;  // ground range of the feet, its square, and height x range
  double* ii_r2_ = nullptr;
  double* ii_hr_ = nullptr;
};

// Tiles a width x height image with w x h windows (the last row and column clipped to the image);
// returns how many it wrote (at most cap).
int tile_windows(int width, int height, int win_w, int win_h, WindowRect* out, int cap);

}  // namespace lagr::stereo
