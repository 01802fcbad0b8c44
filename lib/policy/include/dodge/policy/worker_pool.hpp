#pragma once
// Threads for one network evaluation on large maps. At 2402 nodes a decision is ~50 ms, almost
// all of it in the area encoder's matrix products and row softmax, which split into independent
// tiles of output rows and columns. run(n, task) calls task(i) for every i in [0, n) on the pool's
// threads and the caller's. The tiles are fixed by the shapes alone, never by the thread count,
// and each is computed by the same code whichever thread takes it: a decision is bit for bit the
// same with 1 or 16 threads.
//
// The layers find the pool through PoolScope (a thread-local pointer), so that their signatures
// stay the same for training, where one single-threaded network runs per worker thread.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace dodge::policy {

class WorkerPool {
 public:
  // threads >= 1 in all, the caller's included: threads - 1 are started.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls task(i) for i in [0, n) and returns when all have returned. Allocates nothing; one run
  // at a time (it is not reentrant). Tasks must not throw.
  template <typename Task>
  void run(int n, Task& task) {
    if (n <= 0) return;
    if (workers_.empty() || n == 1) {
      for (int i = 0; i < n; ++i) task(i);
      return;
    }
    dispatch(n, &task, [](void* t, int i) { (*static_cast<Task*>(t))(i); });
  }

 private:
  using Call = void (*)(void*, int);
  void dispatch(int n, void* task, Call call);
  void work();
  void drain();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::uint64_t generation_ = 0;  // a new run, under mutex_
  bool stopping_ = false;
  void* task_ = nullptr;
  Call call_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};   // the next task index to take
  std::atomic<int> acked_{0};  // workers that have left this run
};

// The pool the layers of this thread use while the scope lives (none: everything inline).
class PoolScope {
 public:
  explicit PoolScope(WorkerPool* pool);
  ~PoolScope();
  PoolScope(const PoolScope&) = delete;
  PoolScope& operator=(const PoolScope&) = delete;
  static WorkerPool* current();

 private:
  WorkerPool* previous_;
};

}  // namespace dodge::policy
