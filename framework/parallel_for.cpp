#include "framework/parallel_for.h"

#include <condition_variable>
#include <vector>

namespace lobatto {

namespace {

// True on the pool's workers, and on a caller while its call runs: a parallel_for from inside a
// body then runs serially (and never touches the caller mutex its own thread holds).
thread_local bool inside_pool = false;

class WorkerPool {
 public:
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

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
        wake_.wait(lock, [&] { return stop_ || (generation_ != seen && unclaimed_ > 0); });
        if (stop_) return;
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
  bool stop_ = false;
};

}  // namespace

bool run_on_pool(int workers, const std::function<void()>& task) {
  static WorkerPool pool;
  return pool.run(workers, task);
}

}  // namespace lobatto
