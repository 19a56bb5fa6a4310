#include "platform/replay/recording_devices.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>

#include "core/log.h"
#include "log/log_payloads.h"
#include "log/log_streams.h"

namespace lagr::replay {

void warn_log_failure(const logfmt::LogWriter& log, const Error& err) {
  static std::atomic<bool> warned{false};  // the loop's and the device thread's writers may both fail
  if (warned.exchange(true)) return;
  LAGR_LOG_WARN("%s: recording failed (%s); the run goes on, the log may be incomplete", log.name(), err.message);
}

uint64_t RecordingClock::now_us() {
  const uint64_t t = inner_->now_us();
  Error err;
  if (log_->append(logfmt::kClock, t, nullptr, 0, &err) != Status::kOk) warn_log_failure(*log_, err);
  return t;
}

RecordingStereoCamera::~RecordingStereoCamera() {
  std::free(jpeg_[0]);
  std::free(jpeg_[1]);
}

Status RecordingStereoCamera::init(int width, int height, int jpeg_quality, Error* err) {
  if (width <= 0 || height <= 0 || width > 4096 || height > 4096 || jpeg_quality < 1 || jpeg_quality > 100)
    return fail(err, Status::kInvalidArgument, "recording camera %d: %dx%d at quality %d is out of range", head_,
                width, height, jpeg_quality);
  quality_ = jpeg_quality;
  Status s = encoder_.init(err);
  if (s == Status::kOk) s = decoder_.init(err);
  if (s == Status::kOk) s = pool_.init(2 * image_footprint_bytes(width, height, 3, 1), err);
  if (s == Status::kOk) s = pool_.alloc(width, height, 3, &left_, err);
  if (s == Status::kOk) s = pool_.alloc(width, height, 3, &right_, err);
  if (s != Status::kOk) return s;
  jpeg_capacity_ = io::jpeg_max_bytes(width, height, 3);
  for (auto& b : jpeg_) {
    b = static_cast<uint8_t*>(std::malloc(jpeg_capacity_));
    if (b == nullptr)
      return fail(err, Status::kOutOfMemory, "recording camera %d: no memory for %zu-byte JPEG buffers", head_,
                  jpeg_capacity_);
  }
  return Status::kOk;
}

Status RecordingStereoCamera::encode_decode(ConstImageU8 src, uint8_t* jpeg, size_t* jpeg_bytes, ImageU8 decoded,
                                            Error* err) {
  if (!src.same_size(decoded) || src.channels != 3)
    return fail(err, Status::kInvalidArgument, "%s: a %dx%dx%d frame, the recorder was sized for %dx%dx3",
                inner_->name(), src.width, src.height, src.channels, decoded.width, decoded.height);
  io::JpegEncodeOptions opt;
  opt.quality = quality_;
  Status s = encoder_.encode(src, opt, jpeg, jpeg_capacity_, jpeg_bytes, err);
  if (s == Status::kOk) s = decoder_.decode(jpeg, *jpeg_bytes, decoded, err);
  return s;
}

Status RecordingStereoCamera::grab(uint64_t timeout_us, platform::StereoFrame* out, Error* err) {
  Error gerr;
  const Status s = inner_->grab(timeout_us, out, &gerr);
  logfmt::CameraRecord rec;
  rec.head = static_cast<uint8_t>(head_);
  rec.status = s;
  Error lerr;
  Status ls = Status::kOk;
  if (s == Status::kOk) {
    rec.sequence = out->sequence;
    rec.frame_t_us = out->t_us;
    rec.width = static_cast<uint16_t>(out->left.width);
    rec.height = static_cast<uint16_t>(out->left.height);
    if (out->left_jpeg != nullptr && out->right_jpeg != nullptr) {
      rec.left_jpeg = out->left_jpeg;
      rec.left_jpeg_bytes = static_cast<uint32_t>(out->left_jpeg_bytes);
      rec.right_jpeg = out->right_jpeg;
      rec.right_jpeg_bytes = static_cast<uint32_t>(out->right_jpeg_bytes);
    } else {
      size_t lb = 0, rb = 0;
      ls = encode_decode(out->left, jpeg_[0], &lb, left_, &lerr);
      if (ls == Status::kOk) ls = encode_decode(out->right, jpeg_[1], &rb, right_, &lerr);
      if (ls == Status::kOk) {
        // From here on the controller sees the JPEG's pixels, as replay will.
        out->left = left_;
        out->right = right_;
        out->left_jpeg = jpeg_[0];
        out->left_jpeg_bytes = lb;
        out->right_jpeg = jpeg_[1];
        out->right_jpeg_bytes = rb;
        rec.left_jpeg = jpeg_[0];
        rec.left_jpeg_bytes = static_cast<uint32_t>(lb);
        rec.right_jpeg = jpeg_[1];
        rec.right_jpeg_bytes = static_cast<uint32_t>(rb);
      }
    }
    jpeg_bytes_ += rec.left_jpeg_bytes + rec.right_jpeg_bytes;
  } else {
    snprintf(rec.message, sizeof rec.message, "%s", gerr.message);
  }
  if (ls == Status::kOk) {
    logfmt::ByteSink& sink = log_->begin(logfmt::kCamera, s == Status::kOk ? out->t_us : stamp_->now_us());
    logfmt::encode_camera(rec, &sink);
    ls = log_->commit(&lerr);
  }
  if (ls != Status::kOk) warn_log_failure(*log_, lerr);
  if (s != Status::kOk && err) *err = gerr;
  return s;
}

Status RecordingSerialPort::read(uint8_t* buf, size_t capacity, size_t* got, uint64_t timeout_us, Error* err) {
  *got = 0;
  const Status s = inner_->read(buf, capacity, got, timeout_us, err);
  logfmt::ByteSink& sink = log_->begin(read_stream_, clock_->now_us());
  logfmt::encode_serial(s, buf, s == Status::kOk ? *got : 0, &sink);
  Error lerr;
  if (log_->commit(&lerr) != Status::kOk) warn_log_failure(*log_, lerr);
  return s;
}

Status RecordingSerialPort::write(const uint8_t* buf, size_t bytes, uint64_t timeout_us, Error* err) {
  const Status s = inner_->write(buf, bytes, timeout_us, err);
  logfmt::ByteSink& sink = log_->begin(write_stream_, clock_->now_us());
  logfmt::encode_serial(s, buf, bytes, &sink);
  Error lerr;
  if (log_->commit(&lerr) != Status::kOk) warn_log_failure(*log_, lerr);
  return s;
}

Status RecordingCanBus::send(const platform::CanFrame& frame, uint64_t timeout_us, Error* err) {
  const Status s = inner_->send(frame, timeout_us, err);
  logfmt::ByteSink& sink = log_->begin(logfmt::kCanSend, clock_->now_us());
  logfmt::encode_can(s, frame, &sink);
  Error lerr;
  if (log_->commit(&lerr) != Status::kOk) warn_log_failure(*log_, lerr);
  return s;
}

Status RecordingCanBus::receive(platform::CanFrame* frame, uint64_t timeout_us, Error* err) {
  const Status s = inner_->receive(frame, timeout_us, err);
  logfmt::ByteSink& sink = log_->begin(logfmt::kCanReceive, clock_->now_us());
  logfmt::encode_can(s, s == Status::kOk ? *frame : platform::CanFrame(), &sink);
  Error lerr;
  if (log_->commit(&lerr) != Status::kOk) warn_log_failure(*log_, lerr);
  return s;
}

}  // namespace lagr::replay
