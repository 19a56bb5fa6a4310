#include "app/linux_platform.h"

#include <cstring>
#include <new>

#include "control/safety_config.h"
#include "drivers/drivers_config.h"
#include "map/polar_map.h"
#include "pose/goal.h"
#include "pose/local_tangent_plane.h"

namespace lagr::app {

namespace lx = platform::linux_os;

LinuxRobot::~LinuxRobot() {
  shutdown();
  delete vehicle_;
  for (int h = 0; h < kHeads; ++h) {
    delete socket_[h];
    delete pairs_[h];
    delete v4l2_[h][0];
    delete v4l2_[h][1];
  }
}

void LinuxRobot::shutdown() {
  if (vehicle_) vehicle_->stop();
}

Status LinuxRobot::init(const char* path, Error* err, DeviceRecorder* recorder) {
  Status s = cfg_.load_file(path, err);
  if (s != Status::kOk) return s;
  // Every module's reader, as check-config runs them: a wrong key is an error before a wheel turns.
  map::PolarMapParams map_params;
  pose::Goal goal;
  LinuxVehicleIoConfig vio;
  control::SafetyTiming timing;
  if ((s = map::read_polar_geometry_params(&cfg_, &geometry_, err)) != Status::kOk ||
      (s = map::read_polar_map_params(&cfg_, &map_params, err)) != Status::kOk ||
      (s = pose::read_pose_ekf_params(&cfg_, &pose_, err)) != Status::kOk ||
      (s = pose::read_goal(&cfg_, &goal, err)) != Status::kOk ||
      (s = lx::read_linux_device_config(&cfg_, &devices_, err)) != Status::kOk ||
      (s = drivers::read_motor_driver_config(&cfg_, &vio.motors, err)) != Status::kOk ||
      (s = drivers::read_io_node_config(&cfg_, vio.motors, &vio.io_node, err)) != Status::kOk ||
      (s = drivers::read_imu_driver_config(&cfg_, &vio.imu, err)) != Status::kOk ||
      (s = control::read_safety_params(&cfg_, &vio.safety, &timing, err)) != Status::kOk ||
      (s = cfg_.get_int("devices.camera_fps", 15, 1, 120, &camera_fps_, err)) != Status::kOk ||
      (s = cfg_.check_all_used(err)) != Status::kOk) {
    return s;
  }
  vio.control_period_us = timing.control_period_us;
  if (!pose_.has_origin)
    return fail(err, Status::kInvalidArgument, "%s: [pose] needs origin_lat_deg / origin_lon_deg (the mission's frame)",
                path);
  pose::LocalTangentPlane plane;
  if ((s = plane.set_origin(pose_.origin_lat_deg, pose_.origin_lon_deg, pose_.origin_alt_m, err)) != Status::kOk)
    return s;
  if (goal.kind == pose::Goal::Kind::kNone)
    return fail(err, Status::kInvalidArgument, "%s: [goal] gives no waypoint (lat_deg/lon_deg or x_m/y_m)", path);
  if (goal.kind == pose::Goal::Kind::kLatLon) {
    goal_lat_deg_ = goal.lat_deg;
    goal_lon_deg_ = goal.lon_deg;
  } else {
    double alt = 0;
    plane.to_geodetic(goal.x_m, goal.y_m, 0, &goal_lat_deg_, &goal_lon_deg_, &alt);
  }
  if (devices_.head_count < 1)
    return fail(err, Status::kInvalidArgument, "%s: devices.head_count = 0: the loop needs a stereo head", path);

  if ((s = open_heads(err)) != Status::kOk) return s;
  lx::SerialConfig gc = devices_.gps, ic = devices_.imu;
  if ((s = gps_.open(gc, err)) != Status::kOk) return s;
  if ((s = imu_.open(ic, err)) != Status::kOk) return s;
  if (lx::is_unix_can_interface(devices_.can.interface)) {
    lx::UnixCanConfig uc;
    uc.path = devices_.can.interface + strlen(lx::kUnixCanPrefix);
    uc.monotonic_origin_us = clock_.origin_us();
    if ((s = unix_can_.open(uc, err)) != Status::kOk) return s;
    can_ = &unix_can_;
  } else {
    devices_.can.monotonic_origin_us = clock_.origin_us();
    if ((s = socket_can_.open(devices_.can, err)) != Status::kOk) return s;
    can_ = &socket_can_;
  }
  platform::SerialPort* gps = &gps_;
  platform::SerialPort* imu = &imu_;
  platform::CanBus* can = can_;
  if (recorder != nullptr) recorder->wrap(&gps, &imu, &can);
  vehicle_ = new (std::nothrow) LinuxVehicleIo(vio, &clock_, gps, imu, can);
  if (vehicle_ == nullptr) return fail(err, Status::kOutOfMemory, "linux platform: no memory for the vehicle io");
  return vehicle_->start(err);
}

Status LinuxRobot::open_heads(Error* err) {
  for (int h = 0; h < devices_.head_count; ++h) {
    Status s = read_stereo_calib(devices_.calib[h], &calib_[h], err);
    if (s != Status::kOk) return s;
    if (devices_.stereo_socket[h]) {
      socket_[h] = new (std::nothrow) lx::SocketStereoCamera();
      if (socket_[h] == nullptr) return fail(err, Status::kOutOfMemory, "linux platform: no memory for head %d", h);
      lx::SocketCameraConfig c;
      c.path = devices_.stereo_socket[h];
      c.head = h;
      c.width = calib_[h].width_px;
      c.height = calib_[h].height_px;
      c.monotonic_origin_us = clock_.origin_us();
      if ((s = socket_[h]->init(c, err)) != Status::kOk) return s;
      heads_[h] = socket_[h];
      continue;
    }
    for (int side = 0; side < 2; ++side) {
      v4l2_[h][side] = new (std::nothrow) lx::V4l2Camera();
      if (v4l2_[h][side] == nullptr) return fail(err, Status::kOutOfMemory, "linux platform: no memory for head %d", h);
      lx::V4l2CameraConfig c = devices_.camera[h][side];
      c.width = calib_[h].width_px;
      c.height = calib_[h].height_px;
      c.monotonic_origin_us = clock_.origin_us();
      if ((s = v4l2_[h][side]->init(c, err)) != Status::kOk) return s;
    }
    pairs_[h] = new (std::nothrow) lx::V4l2StereoCamera(h == 0 ? "front" : "rear", v4l2_[h][0], v4l2_[h][1],
                                                         devices_.pairing);
    if (pairs_[h] == nullptr) return fail(err, Status::kOutOfMemory, "linux platform: no memory for head %d", h);
    heads_[h] = pairs_[h];
  }
  return Status::kOk;
}

control::LoopDevices LinuxRobot::loop_devices() {
  control::LoopDevices d;
  d.clock = &clock_;
  d.head_count = devices_.head_count;
  for (int h = 0; h < devices_.head_count; ++h) {
    d.heads[h] = heads_[h];
    d.calib[h] = calib_[h];
  }
  d.io = vehicle_;
  return d;
}

}  // namespace lagr::app
