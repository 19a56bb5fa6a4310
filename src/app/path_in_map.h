// How the course's reference path (the trail or road the operator would drive) looks to the
// long-range planner, for `lagr run` in simulation: after each long-range frame the path ahead of
// the robot, from its nearest point on it, is sampled every sample_m up to ahead_m along it and
// each sample is read in the planner's view (the published field's map costs: walls grown, the
// clearance band) by its range from the robot:
//   lethal    the planner will not cross it there
//   unknown   no camera has said (the field prices it as the seen ground of its range)
//   factor    the traversal factor the field solves with (unknown cells' guesses included)
// and open_along_m is how far along the path the first lethal sample lies (ahead_m if none). Why:
// a trail that is open in the planner's view is what lets the field lead the robot down it; a
// single far "obstacle" verdict across a 1.8 m trail sends every route round through the woods.
// Samples off the map are skipped. Points are world (course) coordinates; the map's are the
// loop's local frame, shift_x/y_m (world minus local) apart. No heap.
#pragma once

#include <cstdint>
#include <cstdio>

#include "platform/sim/course.h"

namespace lagr::app {

struct PathSampleView {
  bool on_map = false;
  bool lethal = false;
  bool unknown = false;
  float factor = 0;  // when not lethal
};
using PathCellFn = PathSampleView (*)(const void* ctx, double x_local_m, double y_local_m);

struct PathInMapParams {
  double sample_m = 1.0;
  double ahead_m = 80.0;
};

constexpr int kPathBands = 4;  // by range from the robot: 0-12, 12-20, 20-40, 40-80 m
extern const double kPathBandEdgesM[kPathBands + 1];
extern const char* const kPathBandNames[kPathBands];

struct PathBandStats {
  long samples = 0, lethal = 0, unknown = 0;
  double factor_sum = 0;  // over the samples that are not lethal
};

class PathInMap {
 public:
  static constexpr int kMaxFrames = 8192;  // open_along_m kept per frame for the median

  // points: the reference polyline in world coordinates (outlives this).
  void init(const sim::Point2f* points, int point_count, const PathInMapParams& p = PathInMapParams());
  // One long-range frame: the robot at (robot_x, robot_y) world; cell reads the planner's view at a
  // local-frame point; local = world - shift.
  void add_frame(double robot_x_m, double robot_y_m, double shift_x_m, double shift_y_m, PathCellFn cell,
                 const void* ctx);

  int frames() const { return frames_; }
  const PathBandStats& band(int b) const { return bands_[b]; }
  // The median over frames of open_along_m (0 with no frame); sorts a copy in place.
  double median_open_along_m();
  double last_open_along_m() const { return frames_ ? open_[frames_ - 1] : 0; }
  // {"frames": N, "open_along_m_median": M, "bands": {"to_12": {"samples": N, "lethal": F,
  //  "unknown": F, "mean_factor": F}, ...}} (fractions of the band's samples; the factor over the
  // samples that are not lethal), and the same as one line for the console.
  void write_json(FILE* f);
  void print_line(FILE* f);

 private:
  // The point of the polyline nearest (x, y): its segment and the distance along the path to it.
  double nearest_along(double x, double y) const;
  void point_at(double along_m, double* x, double* y) const;

  const sim::Point2f* pts_ = nullptr;
  int n_ = 0;
  double length_m_ = 0;
  PathInMapParams p_;
  PathBandStats bands_[kPathBands];
  float open_[kMaxFrames] = {};
  float sorted_[kMaxFrames] = {};
  int frames_ = 0;
};

}  // namespace lagr::app
