#include "batch/worker_pool.h"

#include <algorithm>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace sl {

namespace {
// Nice 19 for the calling thread only (Linux threads have their own nice value). On lavapipe the
// renderer's raster threads and the encoders share the CPU cores; at equal priority the encoders
// preempt raster threads mid-frame and the whole frame waits for the slowest one. Measured on 2
// cores, 120 frames at 1280×720: 0.60–0.62 of the render rate at equal priority, 0.78–0.81 at
// nice 19 (SCHED_IDLE gave the same, 0.80–0.84, but starves the encoders outright while any
// other process keeps the cores busy; nice 19 still gets a share). Elsewhere: no change.
void lowerThisThreadsPriority() {
#ifdef __linux__
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
#endif
}
} // namespace

WorkerPool::WorkerPool(unsigned threads, std::size_t capacity, Priority priority)
    : capacity_(std::max<std::size_t>(capacity, 1)), background_(priority == Priority::Background) {
  for (unsigned i = 0; i < threads; ++i) threads_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  ready_.notify_all();
  for (std::thread &t : threads_) t.join();
}

void WorkerPool::submit(std::function<void()> task) {
  if (threads_.empty()) {
    task();
    return;
  }
  std::unique_lock lock(mutex_);
  space_.wait(lock, [&] { return queue_.size() < capacity_; });
  queue_.push_back(std::move(task));
  lock.unlock();
  ready_.notify_one();
}

void WorkerPool::wait() {
  std::unique_lock lock(mutex_);
  finished_.wait(lock, [&] { return queue_.empty() && running_ == 0; });
}

void WorkerPool::work() {
  if (background_) lowerThisThreadsPriority();
  std::unique_lock lock(mutex_);
  for (;;) {
    ready_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return; // stopping, and nothing left to run
    std::function<void()> task = std::move(queue_.front());
    queue_.pop_front();
    ++running_;
    lock.unlock();
    space_.notify_one();
    task();
    task = nullptr; // release what it holds (a frame's pixels) before taking the next
    lock.lock();
    --running_;
    finished_.notify_all();
  }
}

} // namespace sl
