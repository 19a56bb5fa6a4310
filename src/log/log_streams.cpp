#include "log/log_streams.h"

namespace lagr::logfmt {

const char kFileHeaderText[] =
    "lagr-log 1\n"
    "byte-order little-endian\n"
    "record sync:4=LGR\\xA7 stream:u16 flags:u16 payload:u32 t_us:u64 crc32:u32 payload...\n"
    "stream 0 file_header text\n"
    "stream 1 config text key-value-lines\n"
    "stream 2 clock t_us-only\n"
    "stream 3 camera head:u8 status:u8 pad:u16 sequence:u32 frame_t_us:u64 width:u16 height:u16 "
    "left_jpeg:u32 right_jpeg:u32 message_len:u16 message left_jpeg_bytes right_jpeg_bytes\n"
    "stream 4 vehicle_in status:u8 flags:u8 imu_count:u16 gps_count:u16 message_len:u16 message "
    "imu[t_us:u64 accel:3f32 gyro:3f32 has_orientation:u8 roll:f32 pitch:f32 yaw:f32] "
    "gps[t_us:u64 utc_s:f64 mode:u8 flags:u8 lat:f64 lon:f64 alt:f32 speed:f32 track:f32 sats:u8 hdop:f32] "
    "odometry[t_us:u64 left_mps:f32 right_mps:f32 left_m:f64 right_m:f64] safety[t_us:u64 flags:u8]\n"
    "stream 5 wheel_command output status:u8 t_us:u64 left_mps:f32 right_mps:f32\n"
    "stream 6 map_hash output long_range_frames:u64 map_hash:u64 cost_to_goal_hash:u64\n"
    "stream 7 gps_read status:u8 bytes\n"
    "stream 8 imu_read status:u8 bytes\n"
    "stream 9 gps_write output status:u8 bytes\n"
    "stream 10 imu_write output status:u8 bytes\n"
    "stream 11 can_receive status:u8 id:u32 flags:u8 dlc:u8 data:8 t_us:u64\n"
    "stream 12 can_send output status:u8 id:u32 flags:u8 dlc:u8 data:8 t_us:u64\n"
    "stream 13 long_range_schedule event:u8(1=handed,2=adopted) frame:u64 field_frame:u64\n";

const char* stream_name(uint16_t stream) {
  static const char* const kNames[kStreamCount] = {"file_header", "config",   "clock",     "camera",    "vehicle_in",
                                                   "wheel_command", "map_hash", "gps_read", "imu_read", "gps_write",
                                                   "imu_write", "can_receive", "can_send", "long_range_schedule"};
  return stream < kStreamCount ? kNames[stream] : "?";
}

bool stream_is_output(uint16_t stream) {
  return stream == kWheelCommand || stream == kMapHash || stream == kGpsWrite || stream == kImuWrite ||
         stream == kCanSend;
}

}  // namespace lagr::logfmt
