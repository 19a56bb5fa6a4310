// The simulated course as a driving loop's mission: the pose filter's origin at the course's
// origin, the goal the course's goal as latitude and longitude, the default polar map. What the
// loop tests share (lagr run does the same in src/app/cmd_run.cpp).
#pragma once

#include "control/driving_loop.h"
#include "map/polar_geometry.h"
#include "platform/sim/sim_platform.h"

namespace lagr::testing {

inline void set_course_origin(const sim::Course& c, pose::PoseEkfParams* ekf) {
  ekf->has_origin = true;
  ekf->origin_lat_deg = c.origin_lat_deg;
  ekf->origin_lon_deg = c.origin_lon_deg;
  ekf->origin_alt_m = c.origin_alt_m;
}

// Initialises loop with params p (its origin set here) on sp's course.
// @retval what DrivingLoop::init and make_polar_geometry return
inline Status init_loop_on_course(sim::SimPlatform* sp, control::DrivingLoopParams p,
                                  const control::LoopDevices& dev, control::FarFieldClassifier* far,
                                  control::DrivingLoop* loop, Error* err) {
  const sim::Course& c = sp->world().course();
  set_course_origin(c, &p.ekf);
  double lat, lon;
  sp->robot().local_frame().to_geodetic(c.goal_x_m, c.goal_y_m, &lat, &lon);
  map::PolarGeometry g;
  const Status s = map::make_polar_geometry(map::PolarGeometryParams(), &g, err);
  if (s != Status::kOk) return s;
  return loop->init(p, dev, g, lat, lon, far, err);
}

}  // namespace lagr::testing
