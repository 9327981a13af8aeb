#include "problem/piece_pool.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace omnitraj {

int PiecePool::resolve(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

PiecePool::PiecePool(int threads, Partition partition) : mode_(partition) {
  const int n = resolve(threads);
  bounds_.assign(static_cast<std::size_t>(n) + 1, 0);
  old_ = bounds_;
  seconds_.assign(static_cast<std::size_t>(n), 0.0);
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

void PiecePool::run_block(int index) {
  const int begin = bounds_[static_cast<std::size_t>(index)];
  const int end = bounds_[static_cast<std::size_t>(index) + 1];
  const auto start = std::chrono::steady_clock::now();
  try {
    call_(block_, begin, end, index);
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
  }
  seconds_[static_cast<std::size_t>(index)] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void PiecePool::partition(int pieces, int blocks) {
  const bool again = pieces == last_pieces_ && blocks == last_blocks_;
  last_pieces_ = pieces, last_blocks_ = blocks;
  double total = 0.0;
  for (int w = 0; w < blocks; ++w) total += seconds_[static_cast<std::size_t>(w)];
  if (mode_ == Partition::even || !again || !(total > 0.0)) {
    for (int w = 0; w <= blocks; ++w)
      bounds_[static_cast<std::size_t>(w)] =
          static_cast<int>(static_cast<long long>(w) * pieces / blocks);
    return;
  }
  // The cumulative time is known at the old boundaries; between them it is taken as linear.
  // Each inner boundary moves halfway towards where that curve reaches w / blocks of the
  // total (halfway: timing noise must not make the partition swing).
  std::copy(bounds_.begin(), bounds_.begin() + blocks + 1, old_.begin());
  int b = 0;          // old block holding the target
  double below = 0.0;  // time of the old blocks before b
  int previous = 0;
  for (int w = 1; w < blocks; ++w) {
    const double target = total * w / blocks;
    while (b + 1 < blocks && below + seconds_[static_cast<std::size_t>(b)] < target)
      below += seconds_[static_cast<std::size_t>(b++)];
    const double lo = old_[static_cast<std::size_t>(b)];
    const double hi = old_[static_cast<std::size_t>(b) + 1];
    const double t = seconds_[static_cast<std::size_t>(b)];
    const double at = t > 0.0 ? lo + (hi - lo) * std::clamp((target - below) / t, 0.0, 1.0) : lo;
    int next = static_cast<int>(std::lround(0.5 * (old_[static_cast<std::size_t>(w)] + at)));
    // Non-empty blocks in order: at least one piece before, and enough after for the rest.
    next = std::clamp(next, previous + 1, pieces - (blocks - w));
    bounds_[static_cast<std::size_t>(w)] = next;
    previous = next;
  }
  bounds_[0] = 0;
  bounds_[static_cast<std::size_t>(blocks)] = pieces;
}

void PiecePool::run_erased(int pieces, Call call, void* block) {
  const int blocks = std::min(threads(), std::max(pieces, 1));
  if (blocks <= 1) {
    call(block, 0, pieces, 0);
    return;
  }
  partition(pieces, blocks);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    call_ = call, block_ = block, pieces_ = pieces, blocks_ = blocks;
    error_ = nullptr;
    pending_ = blocks - 1;
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  run_block(0);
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
      run_block(worker);
      lock.lock();
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

}  // namespace omnitraj
