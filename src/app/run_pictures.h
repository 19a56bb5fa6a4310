// The pictures `lagr run` leaves behind, for people:
//   trajectory.png   the course from above (sim/course_map.h) with the driven path and each
//                    intervention marked, like the paper's Fig. 8
//   map_NNNN.png     a polar map snapshot: the map's cost (grey unknown, green to red, magenta
//                    lethal), the cost-to-goal as contour bands, the robot and the goal, north up
//   panel_NNNN.png   one long-range frame as the paper's Fig. 10 panels: the left image, the stereo
//                    supervisor's labels on it, the short-range grid with the maneuvers (chosen one
//                    white), and the map
// Buffers come from one pool sized at init().
#pragma once

#include "control/driving_loop.h"
#include "core/image.h"
#include "core/status.h"
#include "platform/sim/course_map.h"
#include "platform/sim/sim_camera.h"
#include "platform/sim/sim_robot.h"
#include "platform/sim/world.h"

namespace lagr::app {

class RunPictures {
 public:
  static constexpr int kMapPx = 400;         // map snapshots: 400 px square
  static constexpr double kMapSpanM = 100.0;  // covering 100 m
  static constexpr int kGridPx = 320;        // the short-range grid panel

  // @retval kOk, kOutOfMemory, kInvalidArgument (course view)
  Status init(const sim::SimWorld& world, const char* out_dir, Error* err);
  // Without a course (a replay whose course cannot be loaded): maps and panels only.
  Status init_without_course(const char* out_dir, Error* err);
  void note_cycle(const control::CycleReport& r);

  // @retval kOk, kIoError
  Status write_trajectory(const sim::SimRobot& robot, Error* err);
  // The course with a path the caller has (replay: the pose filter's estimate, not the truth).
  Status write_trajectory(const sim::TrajectoryPoint* points, int count, const sim::RunStats& stats, Error* err);
  Status write_map_snapshot(const control::DrivingLoop& loop, const control::CycleReport& r, int index, Error* err);
  Status write_panel(const control::DrivingLoop& loop, const control::CycleReport& r, const sim::SimStereoCamera& head,
                     int index, Error* err);
  Status write_panel(const control::DrivingLoop& loop, const control::CycleReport& r, int index, Error* err);

 private:
  void draw_map(const control::DrivingLoop& loop, const control::CycleReport& r, ImageU8 out);
  void draw_grid(const control::DrivingLoop& loop, const control::CycleReport& r, ImageU8 out);

  Status alloc_pictures(int course_width, int course_height, Error* err);
  const sim::SimWorld* world_ = nullptr;
  const char* out_dir_ = "";
  sim::CourseMapView view_;
  ImagePool pool_;
  ImageU8 course_;  // the same bytes as panel_ (alloc_pictures)
  ImageU8 map_;
  ImageU8 panel_;
  ImageU8 scratch_;
};

}  // namespace lagr::app
