#include "dodge/policy/worker_pool.hpp"

#include <stdexcept>
#include <string>

namespace dodge::policy {
namespace {
thread_local WorkerPool* current_pool = nullptr;
}  // namespace

WorkerPool::WorkerPool(int threads) {
  if (threads < 1) throw std::invalid_argument("WorkerPool: threads must be at least 1, found " + std::to_string(threads));
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void WorkerPool::dispatch(int n, void* task, Call call) {
  {
    const std::lock_guard lock(mutex_);
    task_ = task;
    call_ = call;
    count_ = n;
    next_.store(0, std::memory_order_relaxed);
    acked_.store(0, std::memory_order_relaxed);
    ++generation_;
  }
  wake_.notify_all();
  drain();
  // Every worker acknowledges every run once it has left it, so none is still taking tasks when
  // the next run resets the counter. Waiting is a few microseconds: spin.
  const int workers = static_cast<int>(workers_.size());
  while (acked_.load(std::memory_order_acquire) < workers) std::this_thread::yield();
}

void WorkerPool::drain() {
  for (;;) {
    const int i = next_.fetch_add(1, std::memory_order_relaxed);
    if (i >= count_) return;
    call_(task_, i);
  }
}

void WorkerPool::work() {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
    }
    drain();
    acked_.fetch_add(1, std::memory_order_release);
  }
}

PoolScope::PoolScope(WorkerPool* pool) : previous_(current_pool) { current_pool = pool; }
PoolScope::~PoolScope() { current_pool = previous_; }
WorkerPool* PoolScope::current() { return current_pool; }

}  // namespace dodge::policy
