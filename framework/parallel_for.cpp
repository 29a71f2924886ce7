#include "framework/parallel_for.h"

#include <pthread.h>

#include <condition_variable>
#include <vector>

namespace lobatto {

namespace {

// True on the pool's workers, and on a caller while its call runs: a parallel_for from inside a
// body then runs serially (and never touches the caller mutex its own thread holds).
thread_local bool inside_pool = false;

class WorkerPool {
 public:
  bool run(int workers, const std::function<void()>& task) {
    if (inside_pool) return false;
    std::unique_lock<std::mutex> busy(caller_, std::try_to_lock);
    if (!busy.owns_lock()) return false;
    inside_pool = true;
    {
      std::lock_guard<std::mutex> lock(m_);
      while (static_cast<int>(threads_.size()) < workers) threads_.emplace_back([this] { loop(); });
      task_ = &task;
      unclaimed_ = workers;
      running_ = workers;
      ++generation_;
    }
    wake_.notify_all();
    task();
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [this] { return running_ == 0; });
    task_ = nullptr;
    inside_pool = false;
    return true;
  }

 private:
  void loop() {
    inside_pool = true;
    long seen = 0;
    for (;;) {
      const std::function<void()>* task;
      {
        std::unique_lock<std::mutex> lock(m_);
        // A worker takes part in a call only while that call still wants workers.
        wake_.wait(lock, [&] { return generation_ != seen && unclaimed_ > 0; });
        seen = generation_;
        --unclaimed_;
        task = task_;
      }
      (*task)();
      std::lock_guard<std::mutex> lock(m_);
      if (--running_ == 0) done_.notify_one();
    }
  }

  std::mutex caller_;  // one call at a time
  std::mutex m_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> threads_;
  const std::function<void()>* task_ = nullptr;
  long generation_ = 0;
  int unclaimed_ = 0, running_ = 0;
};

// The pool is never destroyed: its idle workers end with the process. A fork()ed child (the
// sweep's and compare's point processes) has none of the parent's threads, so it gets a fresh
// pool; the parent's is left untouched in the child's copy of memory.
std::atomic<WorkerPool*> current_pool{nullptr};

WorkerPool& pool() {
  static const bool created = [] {
    current_pool.store(new WorkerPool);
    pthread_atfork(nullptr, nullptr, [] { current_pool.store(new WorkerPool); });
    return true;
  }();
  (void)created;
  return *current_pool.load();
}

}  // namespace

bool run_on_pool(int workers, const std::function<void()>& task) { return pool().run(workers, task); }

}  // namespace lobatto
