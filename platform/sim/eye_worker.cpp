#include "platform/sim/eye_worker.h"

#include <cstring>

namespace lagr::sim {

EyeWorker::~EyeWorker() {
  if (!started_) return;
  pthread_mutex_lock(&mu_);
  stop_ = true;
  pthread_cond_signal(&wake_);
  pthread_mutex_unlock(&mu_);
  pthread_join(thread_, nullptr);
}

Status EyeWorker::start(Error* err) {
  if (started_) return Status::kOk;
  const int rc = pthread_create(&thread_, nullptr, &EyeWorker::thread_main, this);
  if (rc != 0) return fail(err, Status::kIoError, "renderer: eye thread: pthread_create: %s", strerror(rc));
  started_ = true;
  return Status::kOk;
}

void EyeWorker::post(Job job, void* context, int arg) {
  pthread_mutex_lock(&mu_);
  job_ = job;
  context_ = context;
  arg_ = arg;
  pending_ = true;
  pthread_cond_signal(&wake_);
  pthread_mutex_unlock(&mu_);
}

void EyeWorker::wait() {
  pthread_mutex_lock(&mu_);
  while (pending_) pthread_cond_wait(&done_, &mu_);
  pthread_mutex_unlock(&mu_);
}

void* EyeWorker::thread_main(void* self) {
  static_cast<EyeWorker*>(self)->loop();
  return nullptr;
}

void EyeWorker::loop() {
  pthread_mutex_lock(&mu_);
  for (;;) {
    while (!pending_ && !stop_) pthread_cond_wait(&wake_, &mu_);
    if (stop_) break;
    const Job job = job_;
    void* const context = context_;
    const int arg = arg_;
    pthread_mutex_unlock(&mu_);
    job(context, arg);
    pthread_mutex_lock(&mu_);
    pending_ = false;
    pthread_cond_signal(&done_);
  }
  pthread_mutex_unlock(&mu_);
}

}  // namespace lagr::sim
