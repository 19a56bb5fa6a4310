#include "platform/hil/render_worker.h"

#include <time.h>

#include "core/cpu_clock.h"
#include "proto/camera_stream.h"

namespace lagr::hil {
namespace {

double wall_ms() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

struct Lock {
  explicit Lock(pthread_mutex_t* m) : m_(m) { pthread_mutex_lock(m_); }
  ~Lock() { pthread_mutex_unlock(m_); }
  pthread_mutex_t* m_;
};

}  // namespace

Status RenderWorker::init(const sim::SimWorld* world, const StereoCalib* calib, int heads, int jpeg_quality,
                          uint32_t noise_seed, Error* err) {
  if (started_) return fail(err, Status::kInvalidArgument, "render worker: init called twice");
  if (heads < 1 || heads > kMaxHeads || jpeg_quality < 1 || jpeg_quality > 100)
    return fail(err, Status::kInvalidArgument, "render worker: %d heads, JPEG quality %d", heads, jpeg_quality);
  world_ = world;
  heads_ = heads;
  quality_ = jpeg_quality;
  int w = 0, h = 0;
  for (int i = 0; i < heads; ++i) {
    calib_[i] = calib[i];
    Status s = model_[i].init(calib[i], err);
    if (s != Status::kOk) return s;
    if ((s = renderer_[i].init(world, calib[i], err)) != Status::kOk) return s;
    renderer_[i].set_noise_seed(noise_seed);
    // The right eye in a thread of its own: a pair reaches the controller about one eye sooner.
    if ((s = renderer_[i].set_parallel_eyes(true, err)) != Status::kOk) return s;
    if (calib[i].width_px > w) w = calib[i].width_px;
    if (calib[i].height_px > h) h = calib[i].height_px;
  }
  capacity_ = proto::kCameraStreamHeaderBytes + io::jpeg_max_bytes(w, h, 3);
  for (auto& b : buffer_) {
    Status s = b.allocate(capacity_, "camera message", err);
    if (s != Status::kOk) return s;
  }
  Status s = encoder_.init(err);
  if (s != Status::kOk) return s;
  quit_ = false;
  if (pthread_create(&thread_, nullptr, &RenderWorker::thread_main, this) != 0)
    return fail(err, Status::kIoError, "render worker: cannot start its thread");
  started_ = true;
  return Status::kOk;
}

void RenderWorker::stop() {
  if (!started_) return;
  {
    Lock l(&mu_);
    quit_ = true;
    pthread_cond_signal(&cv_);
  }
  pthread_join(thread_, nullptr);
  started_ = false;
}

bool RenderWorker::submit(int head, const Eigen::Isometry3d& T_world_from_vehicle, uint32_t sequence,
                          uint64_t exposure_monotonic_us) {
  if (head < 0 || head >= heads_) return false;
  Lock l(&mu_);
  if (state_ != State::kIdle) return false;
  job_head_ = head;
  job_sequence_ = sequence;
  job_exposure_us_ = exposure_monotonic_us;
  job_pose_ = T_world_from_vehicle * model_[head].T_vehicle_from_camera();
  state_ = State::kQueued;
  pthread_cond_signal(&cv_);
  return true;
}

bool RenderWorker::take(RenderedMessages* out) {
  Lock l(&mu_);
  if (state_ != State::kDone) return false;
  *out = done_;
  state_ = State::kIdle;
  return true;
}

void* RenderWorker::thread_main(void* self) {
  static_cast<RenderWorker*>(self)->run();
  return nullptr;
}

void RenderWorker::run() {
  for (;;) {
    {
      Lock l(&mu_);
      while (!quit_ && state_ != State::kQueued) pthread_cond_wait(&cv_, &mu_);
      if (quit_) return;
      state_ = State::kRendering;
    }
    const bool ok = render_job();
    Lock l(&mu_);
    state_ = ok ? State::kDone : State::kIdle;
  }
}

bool RenderWorker::render_job() {
  const double c0 = thread_cpu_ms(), w0 = wall_ms();
  const int head = job_head_;
  sim::RenderedPair pair;
  // The noise frame number: distinct for every frame of either head, as SimStereoCamera numbers it.
  const uint32_t frame = job_sequence_ * kMaxHeads + static_cast<uint32_t>(head);
  Error e;
  if (renderer_[head].render(job_pose_, frame, &pair, &e) != Status::kOk) {
    last_error_ = e;
    ++failures_;
    return false;
  }
  const ConstImageU8 eyes[2] = {pair.left, pair.right};
  io::JpegEncodeOptions opt;
  opt.quality = quality_;
  opt.chroma = io::JpegChroma::k422;  // as UVC cameras send it
  for (int eye = 0; eye < 2; ++eye) {
    uint8_t* msg = buffer_[eye].data();
    size_t jpeg_bytes = 0;
    if (encoder_.encode(eyes[eye], opt, msg + proto::kCameraStreamHeaderBytes,
                        capacity_ - proto::kCameraStreamHeaderBytes, &jpeg_bytes, &e) != Status::kOk) {
      last_error_ = e;
      ++failures_;
      return false;
    }
    proto::CameraStreamHeader h;
    h.head = static_cast<uint8_t>(head);
    h.eye = static_cast<uint8_t>(eye);
    h.sequence = job_sequence_;
    h.exposure_monotonic_us = job_exposure_us_;
    h.width = static_cast<uint16_t>(eyes[eye].width);
    h.height = static_cast<uint16_t>(eyes[eye].height);
    h.jpeg_bytes = static_cast<uint32_t>(jpeg_bytes);
    proto::encode_camera_stream_header(h, msg);
    done_.msg[eye] = msg;
    done_.bytes[eye] = proto::kCameraStreamHeaderBytes + jpeg_bytes;
  }
  done_.head = head;
  done_.sequence = job_sequence_;
  done_.render_cpu_ms = thread_cpu_ms() - c0;
  done_.render_wall_ms = wall_ms() - w0;
  return true;
}

}  // namespace lagr::hil
