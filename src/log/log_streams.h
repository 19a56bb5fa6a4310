// The log's streams: what each record's payload holds. Every log starts with a kFileHeader
// record whose payload is this table as text (kFileHeaderText), so a log describes itself.
//
// Inputs are what crossed a platform seam into the controller; outputs are what the controller
// produced, recorded so a replay can be checked against them bit for bit.
#pragma once

#include <cstdint>

namespace lagr::logfmt {

enum Stream : uint16_t {
  kFileHeader = 0,  // text: kFileHeaderText
  kConfig = 1,      // text: "key value" lines, the run's configuration (replay rebuilds from it)
  kClock = 2,       // input: one Clock::now_us() call; t_us is its value, no payload
  kCamera = 3,      // input: one StereoCamera::grab() (see log_payloads.h)
  kVehicleIn = 4,   // input: one VehicleIo::poll(): status and the sensor batch
  kWheelCommand = 5,  // output: one VehicleIo::send(): status and the command
  kMapHash = 6,     // output: after a long-range frame: frame count, hash of the map and cost-to-goal
  kGpsRead = 7,     // input: one SerialPort::read() of the GPS: status and the bytes
  kImuRead = 8,     // input: one SerialPort::read() of the IMU
  kGpsWrite = 9,    // output: one SerialPort::write() to the GPS: status and the bytes
  kImuWrite = 10,   // output
  kCanReceive = 11,  // input: one CanBus::receive(): status and the frame
  kCanSend = 12,    // output: one CanBus::send(): status and the frame
  kLongRangeSchedule = 13,  // input: threaded loop: a frame handed to the long-range worker, or a result adopted
  kStreamCount = 14,
};

const char* stream_name(uint16_t stream);  // "?" for an unknown stream
bool stream_is_output(uint16_t stream);

// The format's magic line and the stream table, as written in every kFileHeader record.
extern const char kFileHeaderText[];
constexpr char kFormatMagic[] = "lagr-log 1\n";

}  // namespace lagr::logfmt
