#include "problem/piece_pool.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace omnitraj {

namespace {

// Waits until done() or until this thread has spun for 5 ms. Runs come back to back during a
// solve and their blocks end within microseconds of each other, while a futex sleep and
// wake-up costs as much as a block. Measured on a 2-core KVM guest, each choice below against
// the one before it (bench/README.md, "The pool on a virtual machine"):
// - Only time this thread ran counts (a gap between two clock reads longer than any poll
//   means it was descheduled), and the budget is long. With 200 us of wall clock the budget
//   ran out while the caller and a worker shared one core; the worker slept, its wake-up put
//   it back on the caller's core, and the two stayed there. Spinning keeps both runnable, so
//   the kernel spreads them.
// - No pause instruction in the poll: in a guest, a run of pauses exits to the hypervisor
//   (pause-loop exiting), and 2 threads were slower with it than without.
// - A yield after the first 20 us, so that a spinning thread on a busy machine lets the
//   others run.
template <class Done>
void spin_until(Done&& done) {
  using Clock = std::chrono::steady_clock;
  constexpr auto kSpin = std::chrono::microseconds(5000), kYield = std::chrono::microseconds(20);
  constexpr auto kGap = std::chrono::microseconds(20);  // longer: descheduled meanwhile
  Clock::duration spun{0};
  auto last = Clock::now();
  for (unsigned k = 1; !done(); ++k) {
    if (k % 64 != 0) continue;  // a clock read every 64 polls
    const auto now = Clock::now();
    if (now - last < kGap) spun += now - last;
    last = now;
    if (spun >= kSpin) return;
    if (spun >= kYield) std::this_thread::yield();
  }
}

}  // namespace

int PiecePool::resolve(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

PiecePool::Balance::Balance(const PiecePool& pool)
    : bounds(static_cast<std::size_t>(pool.threads()) + 1, 0),
      old(bounds),
      seconds(static_cast<std::size_t>(pool.threads()), 0.0) {}

PiecePool::PiecePool(int threads) {
  const int n = resolve(threads);
  even_.assign(static_cast<std::size_t>(n) + 1, 0);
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
  const int begin = bounds_[index], end = bounds_[index + 1];
  const auto start = std::chrono::steady_clock::now();
  try {
    call_(block_, begin, end, index);
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
  }
  if (seconds_)
    seconds_[index] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void PiecePool::partition(int pieces, int blocks, Balance* balance) {
  auto even = [&](std::vector<int>& b) {
    for (int w = 0; w <= blocks; ++w)
      b[static_cast<std::size_t>(w)] = static_cast<int>(static_cast<long long>(w) * pieces / blocks);
  };
  if (!balance) {
    even(even_);
    bounds_ = even_.data();
    seconds_ = nullptr;
    return;
  }
  Balance& B = *balance;
  if (B.seconds.size() < static_cast<std::size_t>(blocks))
    throw std::invalid_argument("PiecePool: a Balance made for a pool with fewer threads");
  bounds_ = B.bounds.data();
  seconds_ = B.seconds.data();
  const bool again = pieces == B.last_pieces && blocks == B.last_blocks;
  B.last_pieces = pieces, B.last_blocks = blocks;
  double total = 0.0;
  for (int w = 0; w < blocks; ++w) total += B.seconds[static_cast<std::size_t>(w)];
  if (!again || !(total > 0.0)) {
    even(B.bounds);
    return;
  }
  // The cumulative time is known at the old boundaries; between them it is taken as linear.
  // Each inner boundary moves halfway towards where that curve reaches w / blocks of the
  // total (halfway: timing noise must not make the partition swing).
  std::copy(B.bounds.begin(), B.bounds.begin() + blocks + 1, B.old.begin());
  int b = 0;           // old block holding the target
  double below = 0.0;  // time of the old blocks before b
  int previous = 0;
  for (int w = 1; w < blocks; ++w) {
    const double target = total * w / blocks;
    while (b + 1 < blocks && below + B.seconds[static_cast<std::size_t>(b)] < target)
      below += B.seconds[static_cast<std::size_t>(b++)];
    const double lo = B.old[static_cast<std::size_t>(b)];
    const double hi = B.old[static_cast<std::size_t>(b) + 1];
    const double t = B.seconds[static_cast<std::size_t>(b)];
    const double at = t > 0.0 ? lo + (hi - lo) * std::clamp((target - below) / t, 0.0, 1.0) : lo;
    int next = static_cast<int>(std::lround(0.5 * (B.old[static_cast<std::size_t>(w)] + at)));
    // Non-empty blocks in order: at least one piece before, and enough after for the rest.
    next = std::clamp(next, previous + 1, pieces - (blocks - w));
    B.bounds[static_cast<std::size_t>(w)] = next;
    previous = next;
  }
  B.bounds[0] = 0;
  B.bounds[static_cast<std::size_t>(blocks)] = pieces;
}

void PiecePool::run_erased(int pieces, Balance* balance, Call call, void* block) {
  const int blocks = std::min(threads(), std::max(pieces, 1));
  if (blocks <= 1) {
    call(block, 0, pieces, 0);
    return;
  }
  // Every worker acknowledged the last run (below), so none reads these fields now.
  partition(pieces, blocks, balance);
  call_ = call, block_ = block, pieces_ = pieces, blocks_ = blocks;
  error_ = nullptr;
  pending_.store(threads() - 1, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  // A worker that found no new run and is about to sleep holds the mutex until it sleeps:
  // taking it here means the notification cannot come before that worker's wait.
  { std::lock_guard<std::mutex> sync(mutex_); }
  wake_.notify_all();
  run_block(0);
  // The other blocks usually end within microseconds of this one.
  spin_until([this] { return pending_.load(std::memory_order_acquire) == 0; });
  if (pending_.load(std::memory_order_acquire) != 0) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_.load(std::memory_order_acquire) == 0; });
  }
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void PiecePool::work(int worker) {
  unsigned seen = 0;
  while (true) {
    // Evaluations come back to back during a solve: waking a worker should not cost a futex
    // round trip on every run. A run seen while spinning is taken without the mutex: its
    // fields were written before generation_ moved on (release, acquire here).
    auto moved = [&] { return generation_.load(std::memory_order_acquire) != seen; };
    spin_until(moved);
    if (!moved()) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, moved);
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stop_) return;
    if (worker < blocks_) run_block(worker);
    // Every worker acknowledges every run, with a block or without, so that the caller
    // writes the next run's fields only when no worker reads this run's.
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      // Through the mutex, so that a caller that found blocks pending and is about to
      // sleep is asleep before the notification.
      { std::lock_guard<std::mutex> sync(mutex_); }
      done_.notify_one();
    }
  }
}

}  // namespace omnitraj
