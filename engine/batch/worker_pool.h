#pragma once
// A fixed set of threads that run tasks (in the batch: encode and write one frame) fed through a
// bounded queue. submit() blocks while `capacity` tasks are waiting, so the work in flight, and
// the memory it holds, stays bounded however many tasks a caller produces. With 0 threads,
// submit() runs the task at once on the caller's thread (the serial baseline).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sl {

class WorkerPool {
public:
  // Background: the threads run at the lowest priority (nice 19), so that they take the CPU time
  // the caller's other threads leave (worker_pool.cpp says why the batch wants this).
  enum class Priority { Normal, Background };
  WorkerPool(unsigned threads, std::size_t capacity, Priority priority = Priority::Normal);
  ~WorkerPool(); // runs every task submitted, then joins the threads
  WorkerPool(const WorkerPool &) = delete;
  WorkerPool &operator=(const WorkerPool &) = delete;

  void submit(std::function<void()> task);
  void wait(); // until every task submitted so far has finished
  unsigned threads() const { return unsigned(threads_.size()); }

private:
  void work();

  std::mutex mutex_;
  std::condition_variable ready_;    // a task was queued, or the pool is stopping
  std::condition_variable space_;    // a task left the queue
  std::condition_variable finished_; // a task finished
  std::deque<std::function<void()>> queue_;
  std::size_t capacity_;
  std::size_t running_ = 0;
  bool stopping_ = false;
  bool background_ = false;
  std::vector<std::thread> threads_;
};

} // namespace sl
