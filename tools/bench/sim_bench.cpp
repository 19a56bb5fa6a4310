// The simulator's stereo renderer: one pair (both 512x384 images, depth and classes of the left
// camera) of the LAGR head 0 along the wooded-path trail, cycling through views from the start
// (open grass and the trail), the scrub-bordered trail and the tall-grass meadow. The world is
// built once, untimed (its build time is reported separately, one run).
#include <time.h>

#include <cmath>

#include "core/cpu_clock.h"
#include "platform/sim/course_library.h"
#include "platform/sim/lagr_heads.h"
#include "platform/sim/renderer.h"
#include "platform/sim/vehicle.h"
#include "tools/bench/bench.h"

namespace lagr::bench {
namespace {

void bench_sim_render() {
  static sim::Course course;
  static sim::SimWorld world;
  Error err;
  if (sim::load_course("wooded-path", &course, &err) != Status::kOk) {
    report("sim_render_stereo_ms", NAN);
    return;
  }
  const double t0 = now_ms();
  if (world.init(course, &err) != Status::kOk) {
    report("sim_render_stereo_ms", NAN);
    return;
  }
  report("sim_world_build_ms", now_ms() - t0);
  const StereoCalib calib = sim::lagr_head_calib(0, course.camera_roll_deg);
  static sim::StereoRenderer renderer;
  StereoCameraModel model;
  if (renderer.init(&world, calib, &err) != Status::kOk || model.init(calib, &err) != Status::kOk) {
    report("sim_render_stereo_ms", NAN);
    return;
  }
  // Views along the trail: start, scrub walls, meadow, scrub again.
  const double views[][3] = {{0, 0, 0.35}, {30, 0, 0.0}, {62, 6.2, 0.4}, {120, -4, -0.4}};
  Eigen::Isometry3d poses[4];
  for (int i = 0; i < 4; ++i) {
    sim::Vehicle v;
    v.init(&world, sim::VehicleParams());
    v.place(views[i][0], views[i][1], views[i][2]);
    const sim::VehicleState& s = v.state();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(s.pitch_rad, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(s.roll_rad, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(s.x_m, s.y_m, s.z_m);
    poses[i] = T * model.T_vehicle_from_camera();
  }
  int k = 0;
  sim::RenderedPair pair;
  constexpr int kReps = 12;
  double cpu[kReps];
  const Stats st = time_ms([&] {
    const double c0 = thread_cpu_ms();
    renderer.render(poses[k % 4], static_cast<uint32_t>(k), &pair, nullptr);
    if (k >= 4 && k - 4 < kReps) cpu[k - 4] = thread_cpu_ms() - c0;
    keep(pair.left.data);
    ++k;
  }, kReps, 4);
  report("sim_render_stereo_ms", st);
  // The thread's CPU time too: on the shared machine wall time swells with the load, CPU time
  // much less.
  report("sim_render_stereo_cpu_ms", stats_of(cpu, kReps));
  // The right eye in its own thread (as the simulated heads run): the pair's wall time on two cores.
  if (renderer.set_parallel_eyes(true, &err) != Status::kOk) {
    report("sim_render_stereo_parallel_ms", NAN);
    return;
  }
  const Stats par = time_ms([&] {
    renderer.render(poses[k % 4], static_cast<uint32_t>(k), &pair, nullptr);
    keep(pair.left.data);
    ++k;
  }, kReps, 4);
  report("sim_render_stereo_parallel_ms", par);
}

LAGR_BENCH("sim_render_stereo", bench_sim_render);

}  // namespace
}  // namespace lagr::bench
