#include "framework/parallel_for.h"

#include <pthread.h>

#include <chrono>
#include <condition_variable>
#include <vector>

namespace lobatto {

namespace {

// True on the pool's workers, and on a caller while its call runs: a parallel_for from inside a
// body then runs serially (and never touches the caller mutex its own thread holds).
thread_local bool inside_pool = false;

// Waking a blocked thread costs a sizeable part of an NLP evaluation, which calls parallel_for
// several times in a row: so a worker spins for a while before it blocks, the caller does not
// wait for workers that have not woken by the time it has taken the last item, and it spins
// briefly for those still running.
constexpr auto kSpin = std::chrono::microseconds(200);

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

template <class Done>
bool spin_until(Done&& done) {
  const auto deadline = std::chrono::steady_clock::now() + kSpin;
  for (int i = 0;; ++i) {
    if (done()) return true;
    if (i % 64 == 63 && std::chrono::steady_clock::now() > deadline) return false;
    cpu_relax();
  }
}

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
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    task();
    // Every item is taken once the caller's task() returns: a worker still asleep is not needed.
    {
      std::lock_guard<std::mutex> lock(m_);
      unclaimed_ = 0;
    }
    if (!spin_until([this] { return running_.load(std::memory_order_acquire) == 0; })) {
      std::unique_lock<std::mutex> lock(m_);
      done_.wait(lock, [this] { return running_.load() == 0; });
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      task_ = nullptr;
    }
    inside_pool = false;
    return true;
  }

 private:
  void loop() {
    inside_pool = true;
    long seen = 0;
    for (;;) {
      spin_until([&] { return generation_.load(std::memory_order_acquire) != seen; });
      const std::function<void()>* task = nullptr;
      {
        std::unique_lock<std::mutex> lock(m_);
        wake_.wait(lock, [&] { return generation_.load() != seen; });
        seen = generation_.load();
        // A worker takes part in a call only while that call still wants workers.
        if (unclaimed_ > 0) {
          --unclaimed_;
          running_.fetch_add(1);
          task = task_;
        }
      }
      if (!task) continue;
      (*task)();
      std::lock_guard<std::mutex> lock(m_);
      if (running_.fetch_sub(1) == 1) done_.notify_one();
    }
  }

  std::mutex caller_;  // one call at a time
  std::mutex m_;       // guards task_, unclaimed_ and the changes of generation_
  std::condition_variable wake_, done_;
  std::vector<std::thread> threads_;
  const std::function<void()>* task_ = nullptr;
  std::atomic<long> generation_{0};
  int unclaimed_ = 0;
  std::atomic<int> running_{0};  // workers that took part in the current call and are not done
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
