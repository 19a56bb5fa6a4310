#include "log/log_payloads.h"

namespace lagr::logfmt {

bool decode_status(uint8_t v, Status* out) {
  if (v > static_cast<uint8_t>(Status::kFault)) return false;
  *out = static_cast<Status>(v);
  return true;
}

void encode_camera(const CameraRecord& r, ByteSink* out) {
  out->u8(r.head);
  out->u8(static_cast<uint8_t>(r.status));
  out->u16(0);
  out->u32(r.sequence);
  out->u64(r.frame_t_us);
  out->u16(r.width);
  out->u16(r.height);
  out->u32(r.left_jpeg_bytes);
  out->u32(r.right_jpeg_bytes);
  out->text(r.message);
  out->bytes(r.left_jpeg, r.left_jpeg_bytes);
  out->bytes(r.right_jpeg, r.right_jpeg_bytes);
}

bool decode_camera(const uint8_t* payload, size_t bytes, CameraRecord* out) {
  ByteSource in(payload, bytes);
  CameraRecord r;
  r.head = in.u8();
  const uint8_t status = in.u8();
  in.u16();
  r.sequence = in.u32();
  r.frame_t_us = in.u64();
  r.width = in.u16();
  r.height = in.u16();
  r.left_jpeg_bytes = in.u32();
  r.right_jpeg_bytes = in.u32();
  in.text(r.message, sizeof r.message);
  r.left_jpeg = in.view(r.left_jpeg_bytes);
  r.right_jpeg = in.view(r.right_jpeg_bytes);
  if (!in.ok() || in.remaining() != 0 || !decode_status(status, &r.status)) return false;
  if (r.status == Status::kOk && (r.left_jpeg_bytes == 0 || r.right_jpeg_bytes == 0)) return false;
  *out = r;
  return true;
}

void encode_wheel_command(Status status, const msg::WheelCommand& cmd, ByteSink* out) {
  out->u8(static_cast<uint8_t>(status));
  out->u64(cmd.t_us);
  out->f32(cmd.left_mps);
  out->f32(cmd.right_mps);
}

bool decode_wheel_command(const uint8_t* payload, size_t bytes, Status* status, msg::WheelCommand* cmd) {
  ByteSource in(payload, bytes);
  const uint8_t s = in.u8();
  msg::WheelCommand c;
  c.t_us = in.u64();
  c.left_mps = in.f32();
  c.right_mps = in.f32();
  if (!in.ok() || in.remaining() != 0 || !decode_status(s, status)) return false;
  *cmd = c;
  return true;
}

void encode_map_hash(const MapHashRecord& r, ByteSink* out) {
  out->u64(r.long_range_frames);
  out->u64(r.map_hash);
  out->u64(r.cost_to_goal_hash);
}

bool decode_map_hash(const uint8_t* payload, size_t bytes, MapHashRecord* out) {
  ByteSource in(payload, bytes);
  MapHashRecord r;
  r.long_range_frames = in.u64();
  r.map_hash = in.u64();
  r.cost_to_goal_hash = in.u64();
  if (!in.ok() || in.remaining() != 0) return false;
  *out = r;
  return true;
}

void encode_schedule(const ScheduleRecord& r, ByteSink* out) {
  out->u8(static_cast<uint8_t>(r.event));
  out->u64(r.frame);
  out->u64(r.field_frame);
}

bool decode_schedule(const uint8_t* payload, size_t bytes, ScheduleRecord* out) {
  ByteSource in(payload, bytes);
  ScheduleRecord r;
  const uint8_t e = in.u8();
  r.frame = in.u64();
  r.field_frame = in.u64();
  if (!in.ok() || in.remaining() != 0 || (e != 1 && e != 2)) return false;
  r.event = static_cast<ScheduleEvent>(e);
  *out = r;
  return true;
}

void encode_serial(Status status, const uint8_t* data, size_t bytes, ByteSink* out) {
  out->u8(static_cast<uint8_t>(status));
  out->bytes(data, bytes);
}

bool decode_serial(const uint8_t* payload, size_t bytes, Status* status, const uint8_t** data, size_t* data_bytes) {
  if (bytes < 1 || !decode_status(payload[0], status)) return false;
  *data = payload + 1;
  *data_bytes = bytes - 1;
  return true;
}

void encode_can(Status status, const platform::CanFrame& f, ByteSink* out) {
  out->u8(static_cast<uint8_t>(status));
  out->u32(f.id);
  out->u8(static_cast<uint8_t>((f.extended ? 1 : 0) | (f.rtr ? 2 : 0) | (f.error ? 4 : 0)));
  out->u8(f.dlc);
  out->bytes(f.data, 8);
  out->u64(f.t_us);
}

bool decode_can(const uint8_t* payload, size_t bytes, Status* status, platform::CanFrame* f) {
  ByteSource in(payload, bytes);
  const uint8_t s = in.u8();
  platform::CanFrame c;
  c.id = in.u32();
  const uint8_t flags = in.u8();
  c.dlc = in.u8();
  const uint8_t* d = in.view(8);
  c.t_us = in.u64();
  if (!in.ok() || in.remaining() != 0 || !decode_status(s, status) || c.dlc > 8 || (flags & ~7u) != 0) return false;
  c.extended = flags & 1;
  c.rtr = flags & 2;
  c.error = flags & 4;
  for (int i = 0; i < 8; ++i) c.data[i] = d[i];
  *f = c;
  return true;
}

void encode_imu(const msg::ImuSample& s, ByteSink* out) {
  out->u64(s.t_us);
  for (float v : s.accel_mps2) out->f32(v);
  for (float v : s.gyro_radps) out->f32(v);
  out->u8(s.has_orientation ? 1 : 0);
  out->f32(s.roll_rad);
  out->f32(s.pitch_rad);
  out->f32(s.yaw_rad);
}

void decode_imu(ByteSource* in, msg::ImuSample* s) {
  s->t_us = in->u64();
  for (float& v : s->accel_mps2) v = in->f32();
  for (float& v : s->gyro_radps) v = in->f32();
  s->has_orientation = in->u8() != 0;
  s->roll_rad = in->f32();
  s->pitch_rad = in->f32();
  s->yaw_rad = in->f32();
}

void encode_gps(const msg::GpsFix& f, ByteSink* out) {
  out->u64(f.t_us);
  out->f64(f.utc_s);
  out->u8(f.mode);
  out->u8(static_cast<uint8_t>((f.has_latlon ? 1 : 0) | (f.has_alt ? 2 : 0) | (f.has_speed ? 4 : 0) |
                               (f.has_track ? 8 : 0)));
  out->f64(f.lat_deg);
  out->f64(f.lon_deg);
  out->f32(f.alt_m);
  out->f32(f.speed_mps);
  out->f32(f.track_deg);
  out->u8(f.sats_used);
  out->f32(f.hdop);
}

void decode_gps(ByteSource* in, msg::GpsFix* f) {
  f->t_us = in->u64();
  f->utc_s = in->f64();
  f->mode = in->u8();
  const uint8_t flags = in->u8();
  f->has_latlon = flags & 1;
  f->has_alt = flags & 2;
  f->has_speed = flags & 4;
  f->has_track = flags & 8;
  f->lat_deg = in->f64();
  f->lon_deg = in->f64();
  f->alt_m = in->f32();
  f->speed_mps = in->f32();
  f->track_deg = in->f32();
  f->sats_used = in->u8();
  f->hdop = in->f32();
}

void encode_odometry(const msg::WheelOdometry& o, ByteSink* out) {
  out->u64(o.t_us);
  out->f32(o.left_mps);
  out->f32(o.right_mps);
  out->f64(o.left_m);
  out->f64(o.right_m);
}

void decode_odometry(ByteSource* in, msg::WheelOdometry* o) {
  o->t_us = in->u64();
  o->left_mps = in->f32();
  o->right_mps = in->f32();
  o->left_m = in->f64();
  o->right_m = in->f64();
}

void encode_safety(const msg::SafetyInputs& s, ByteSink* out) {
  out->u64(s.t_us);
  out->u8(static_cast<uint8_t>((s.estop_pressed ? 1 : 0) | (s.bumper_pressed ? 2 : 0)));
}

void decode_safety(ByteSource* in, msg::SafetyInputs* s) {
  s->t_us = in->u64();
  const uint8_t flags = in->u8();
  s->estop_pressed = flags & 1;
  s->bumper_pressed = flags & 2;
}

}  // namespace lagr::logfmt
