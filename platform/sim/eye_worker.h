// A persistent thread that runs one job at a time for the stereo renderer: the right eye of a pair
// while the caller renders the left, so a pair costs about one eye's time on two cores.
//
// The thread is created by start() (at init, never in the frame loop) and joined by the
// destructor; post() and wait() only take a mutex and a condition variable, so a frame touches
// no heap. The eyes write disjoint buffers, so a pair rendered this way is byte-identical to one
// rendered eye after eye (a test compares).
#pragma once

#include <pthread.h>

#include "core/status.h"

namespace lagr::sim {

class EyeWorker {
 public:
  using Job = void (*)(void* context, int arg);

  EyeWorker() = default;
  ~EyeWorker();
  EyeWorker(const EyeWorker&) = delete;
  EyeWorker& operator=(const EyeWorker&) = delete;

  // @retval kOk, kIoError (the thread could not be created)
  Status start(Error* err);
  bool running() const { return started_; }
  // Hands the worker job(context, arg); the previous job must have been waited for.
  void post(Job job, void* context, int arg);
  // Blocks until the posted job has finished.
  void wait();

 private:
  static void* thread_main(void* self);
  void loop();

  pthread_t thread_{};
  bool started_ = false;
  pthread_mutex_t mu_ = PTHREAD_MUTEX_INITIALIZER;
  pthread_cond_t wake_ = PTHREAD_COND_INITIALIZER;
  pthread_cond_t done_ = PTHREAD_COND_INITIALIZER;
  Job job_ = nullptr;
  void* context_ = nullptr;
  int arg_ = 0;
  bool pending_ = false, stop_ = false;
};

}  // namespace lagr::sim
