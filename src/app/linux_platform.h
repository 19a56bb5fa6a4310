// `lagr run --platform linux`: the robot's devices as the configuration names them, opened once
// at start-up. Cameras: each head a V4L2 pair, or a socket camera when [devices] gives
// front_stereo_socket / rear_stereo_socket (hardware-in-the-loop); each head's calibration from
// front_calib / rear_calib. GPS and IMU: TermiosSerialPort (a UART, or a pseudo-terminal in HIL).
// CAN: SocketCAN, or a unix SOCK_SEQPACKET socket for `can_interface = unix:/path`. The drivers
// run behind LinuxVehicleIo. The clock is CLOCK_MONOTONIC (LinuxClock).
//
// Every section of the file is read by its module's reader and an unknown key is an error, as
// `lagr check-config` reports it. Memory: everything is allocated in init().
#pragma once

#include "app/linux_vehicle_io.h"
#include "app/run_log.h"
#include "control/driving_loop.h"
#include "control/safety.h"
#include "core/config.h"
#include "core/status.h"
#include "map/polar_geometry.h"
#include "platform/linux/linux_clock.h"
#include "platform/linux/linux_device_config.h"
#include "platform/linux/socket_can.h"
#include "platform/linux/socket_stereo_camera.h"
#include "platform/linux/termios_serial.h"
#include "platform/linux/unix_can_bus.h"
#include "platform/linux/v4l2_camera.h"
#include "platform/linux/v4l2_stereo_camera.h"
#include "pose/pose_ekf.h"

namespace lagr::app {

class LinuxRobot {
 public:
  static constexpr int kHeads = platform::linux_os::LinuxDeviceConfig::kMaxHeads;

  LinuxRobot() = default;
  ~LinuxRobot();
  LinuxRobot(const LinuxRobot&) = delete;
  LinuxRobot& operator=(const LinuxRobot&) = delete;

  // Reads the configuration, opens every device and starts the vehicle io's thread. recorder
  // (`--log`, opened): its decorators go around the serial ports and the CAN bus before the
  // thread starts.
  // @retval kOk, or the first reader's / device's status (the message names the file:line or
  //         the device); kInvalidArgument also when [pose] has no origin or [goal] no waypoint
  Status init(const char* config_path, Error* err, DeviceRecorder* recorder = nullptr);

  // The loop's devices: clock, heads with their calibrations, the vehicle io (gate left null).
  control::LoopDevices loop_devices();
  platform::linux_os::LinuxClock& clock() { return clock_; }
  LinuxVehicleIo& vehicle() { return *vehicle_; }
  int head_count() const { return devices_.head_count; }
  // The socket camera of a head, or null for a V4L2 head.
  const platform::linux_os::SocketStereoCamera* socket_head(int i) const { return socket_[i]; }

  const pose::PoseEkfParams& pose_params() const { return pose_; }
  const map::PolarGeometryParams& geometry_params() const { return geometry_; }
  double goal_lat_deg() const { return goal_lat_deg_; }
  double goal_lon_deg() const { return goal_lon_deg_; }
  // Pairs per second each head delivers (devices.camera_fps).
  int camera_fps() const { return camera_fps_; }

  // Stops the vehicle io (zero command first).
  void shutdown();

 private:
  Status open_heads(Error* err);

  Config cfg_;
  platform::linux_os::LinuxClock clock_;
  platform::linux_os::LinuxDeviceConfig devices_;
  pose::PoseEkfParams pose_;
  map::PolarGeometryParams geometry_;
  double goal_lat_deg_ = 0, goal_lon_deg_ = 0;
  int camera_fps_ = 15;
  StereoCalib calib_[kHeads];
  platform::StereoCamera* heads_[kHeads] = {};
  platform::linux_os::SocketStereoCamera* socket_[kHeads] = {};
  platform::linux_os::V4l2Camera* v4l2_[kHeads][2] = {};
  platform::linux_os::V4l2StereoCamera* pairs_[kHeads] = {};
  platform::linux_os::TermiosSerialPort gps_;
  platform::linux_os::TermiosSerialPort imu_;
  platform::linux_os::SocketCanBus socket_can_;
  platform::linux_os::UnixCanBus unix_can_;
  platform::CanBus* can_ = nullptr;
  LinuxVehicleIo* vehicle_ = nullptr;
};

}  // namespace lagr::app
