// Payloads of the log's streams (log_streams.h) in and out of records. Encoders write into a
// ByteSink; decoders read a record's payload, keep views into it for byte blobs, and refuse a
// payload that is short, long or out of range (returning false) rather than half-fill a value.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/status.h"
#include "log/byte_codec.h"
#include "msg/sensors.h"
#include "platform/can.h"

namespace lagr::logfmt {

constexpr size_t kMessageBytes = Error::kMessageBytes;

bool decode_status(uint8_t v, Status* out);

// kCamera: one grab() on one head.
struct CameraRecord {
  uint8_t head = 0;
  Status status = Status::kOk;
  uint32_t sequence = 0;
  uint64_t frame_t_us = 0;
  uint16_t width = 0, height = 0;
  const uint8_t* left_jpeg = nullptr;
  uint32_t left_jpeg_bytes = 0;
  const uint8_t* right_jpeg = nullptr;
  uint32_t right_jpeg_bytes = 0;
  char message[kMessageBytes] = {};  // the grab's error message when status is not kOk
};
void encode_camera(const CameraRecord& r, ByteSink* out);
bool decode_camera(const uint8_t* payload, size_t bytes, CameraRecord* out);

// kWheelCommand: one send() and what it returned.
void encode_wheel_command(Status status, const msg::WheelCommand& cmd, ByteSink* out);
bool decode_wheel_command(const uint8_t* payload, size_t bytes, Status* status, msg::WheelCommand* cmd);

// kMapHash: after a long-range frame.
struct MapHashRecord {
  uint64_t long_range_frames = 0;
  uint64_t map_hash = 0;
  uint64_t cost_to_goal_hash = 0;
};
void encode_map_hash(const MapHashRecord& r, ByteSink* out);
bool decode_map_hash(const uint8_t* payload, size_t bytes, MapHashRecord* out);

// kLongRangeSchedule: the threaded loop's handoffs and adoptions (control/driving_loop.h).
enum class ScheduleEvent : uint8_t { kHanded = 1, kAdopted = 2 };
struct ScheduleRecord {
  ScheduleEvent event = ScheduleEvent::kHanded;
  uint64_t frame = 0;        // handed: the frame; adopted: the frame whose report was taken
  uint64_t field_frame = 0;  // adopted: the frame whose cost-to-goal came with it (0: none new)
};
void encode_schedule(const ScheduleRecord& r, ByteSink* out);
bool decode_schedule(const uint8_t* payload, size_t bytes, ScheduleRecord* out);

// kGpsRead / kImuRead / kGpsWrite / kImuWrite: one call and its bytes (read: the bytes got).
void encode_serial(Status status, const uint8_t* data, size_t bytes, ByteSink* out);
bool decode_serial(const uint8_t* payload, size_t bytes, Status* status, const uint8_t** data, size_t* data_bytes);

// kCanReceive / kCanSend: one call and its frame.
void encode_can(Status status, const platform::CanFrame& f, ByteSink* out);
bool decode_can(const uint8_t* payload, size_t bytes, Status* status, platform::CanFrame* f);

// The sensor messages, field by field (the vehicle_in stream's parts).
void encode_imu(const msg::ImuSample& s, ByteSink* out);
void decode_imu(ByteSource* in, msg::ImuSample* s);
void encode_gps(const msg::GpsFix& f, ByteSink* out);
void decode_gps(ByteSource* in, msg::GpsFix* f);
void encode_odometry(const msg::WheelOdometry& o, ByteSink* out);
void decode_odometry(ByteSource* in, msg::WheelOdometry* o);
void encode_safety(const msg::SafetyInputs& s, ByteSink* out);
void decode_safety(ByteSource* in, msg::SafetyInputs* s);

// FNV-1a, 64 bits: the map hashes.
inline uint64_t fnv1a64(uint64_t h, const void* data, size_t bytes) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
  return h;
}
constexpr uint64_t kFnvOffset = 0xcbf29ce484222325ULL;

}  // namespace lagr::logfmt
