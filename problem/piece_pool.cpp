#include "problem/piece_pool.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

namespace omnitraj {

int PiecePool::resolve(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

PiecePool::PiecePool(int threads) {
  const int n = resolve(threads);
  for (int w = 1; w < n; ++w) workers_.emplace_back([this, w] { work(w); });
}

PiecePool::~PiecePool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void PiecePool::run_block(int index, int blocks) {
  const int begin = static_cast<int>(static_cast<long long>(index) * pieces_ / blocks);
  const int end = static_cast<int>(static_cast<long long>(index + 1) * pieces_ / blocks);
  try {
    call_(block_, begin, end, index);
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
  }
}

void PiecePool::run_erased(int pieces, Call call, void* block) {
  const int blocks = std::min(threads(), std::max(pieces, 1));
  if (blocks <= 1) {
    call(block, 0, pieces, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    call_ = call, block_ = block, pieces_ = pieces, blocks_ = blocks;
    error_ = nullptr;
    pending_ = blocks - 1;
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  run_block(0, blocks);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void PiecePool::work(int worker) {
  unsigned seen = 0;
  while (true) {
    // Evaluations come back to back during a solve: spin briefly before sleeping, so that
    // waking a worker does not cost a futex round trip on every evaluation.
    const auto spin_until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
    while (generation_.load(std::memory_order_acquire) == seen &&
           std::chrono::steady_clock::now() < spin_until)
      std::this_thread::yield();
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
    seen = generation_.load(std::memory_order_acquire);
    if (stop_) return;
    const int blocks = blocks_;
    lock.unlock();
    if (worker < blocks) {
      run_block(worker, blocks);
      lock.lock();
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

}  // namespace omnitraj
