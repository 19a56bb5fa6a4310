// The hardware-in-the-loop simulator's camera: a thread that renders a stereo pair for a pose
// captured at its exposure time and encodes both images as camera-link messages (header +
// MJPEG, proto/camera_stream.h), while the main thread keeps the robot, the serial lines and the
// CAN bus in real time. Rendering costs ~85 ms of CPU per pair here, far more than any other
// device, so it must not hold the real-time loop.
//
// One job at a time: submit() refuses while a job is in flight (the caller counts a dropped
// frame, as a camera whose reader is late drops one); take() hands over the finished messages.
// Buffers, renderers and the encoder are allocated in init(); no heap per frame.
#pragma once

#include <pthread.h>

#include <cstddef>
#include <cstdint>

#include <Eigen/Geometry>

#include "core/camera_model.h"
#include "core/status.h"
#include "io/jpeg_codec.h"
#include "platform/sim/init_array.h"
#include "platform/sim/renderer.h"
#include "platform/sim/world.h"

namespace lagr::hil {

constexpr int kMaxHeads = 2;

struct RenderedMessages {
  int head = 0;
  uint32_t sequence = 0;
  const uint8_t* msg[2] = {};  // left, right: header + JPEG
  size_t bytes[2] = {};
  double render_cpu_ms = 0;    // render + encode, this thread's CPU time (not the right eye's, which renders in its own thread)
  double render_wall_ms = 0;
};

class RenderWorker {
 public:
  RenderWorker() = default;
  ~RenderWorker() { stop(); }
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  // @retval kOk, kInvalidArgument, kOutOfMemory, kIoError (no thread), or the renderer's status
  Status init(const sim::SimWorld* world, const StereoCalib* calib, int heads, int jpeg_quality, uint32_t noise_seed,
              Error* err);
  void stop();

  // Starts rendering head `head` at the vehicle pose T_world_from_vehicle (taken at exposure).
  // Returns false while the previous job is still running or waiting to be taken.
  bool submit(int head, const Eigen::Isometry3d& T_world_from_vehicle, uint32_t sequence,
              uint64_t exposure_monotonic_us);
  // The finished job's messages, valid until the next submit(). Returns false when none is ready.
  bool take(RenderedMessages* out);
  // The last failure (a render or encode error), for the log.
  const char* last_error() const { return last_error_.message; }
  uint32_t failures() const { return failures_; }

 private:
  enum class State : uint8_t { kIdle, kQueued, kRendering, kDone };
  static void* thread_main(void* self);
  void run();
  bool render_job();

  const sim::SimWorld* world_ = nullptr;
  int heads_ = 0;
  int quality_ = 85;
  StereoCalib calib_[kMaxHeads];
  StereoCameraModel model_[kMaxHeads];
  sim::StereoRenderer renderer_[kMaxHeads];
  io::JpegEncoder encoder_;
  sim::InitArray<uint8_t> buffer_[2];
  size_t capacity_ = 0;

  pthread_mutex_t mu_ = PTHREAD_MUTEX_INITIALIZER;
  pthread_cond_t cv_ = PTHREAD_COND_INITIALIZER;
  State state_ = State::kIdle;
  bool quit_ = false;
  int job_head_ = 0;
  uint32_t job_sequence_ = 0;
  uint64_t job_exposure_us_ = 0;
  Eigen::Isometry3d job_pose_ = Eigen::Isometry3d::Identity();
  RenderedMessages done_;
  Error last_error_;
  uint32_t failures_ = 0;
  pthread_t thread_{};
  bool started_ = false;
};

}  // namespace lagr::hil
