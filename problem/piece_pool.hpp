// Pieces evaluated on several threads in contiguous blocks, block w on worker w. Callers keep
// one partial result per piece and sum them in piece order, so they get the same bits for
// any thread count and any partition. The partition is even, or (Partition::balanced) moves
// between runs of the same size towards equal block times, measured: the pieces of a
// trajectory differ in cost (samples in open space skip the attitude), and an even split
// left one thread waiting. The workers live as long as the pool; a run wakes them, the
// calling thread takes the first block itself, and run() returns when every block is done,
// rethrowing the first exception a block threw. run() does not allocate.
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace omnitraj {

class PiecePool {
 public:
  enum class Partition { even, balanced };
  // threads: 1 = no workers (run() calls the block on the caller); 0 = one per core.
  explicit PiecePool(int threads, Partition partition = Partition::even);
  ~PiecePool();
  PiecePool(const PiecePool&) = delete;
  PiecePool& operator=(const PiecePool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  // The threads setting resolved: 0 -> the number of cores (at least 1).
  static int resolve(int threads);

  // Calls block(begin, end) or block(begin, end, w) for n = min(threads(), pieces) non-empty
  // contiguous blocks covering [0, pieces) in order, w = 0 .. n-1 (so w may index per-thread
  // scratch). Even: block w is [w * pieces / n, (w + 1) * pieces / n). Balanced: the same on
  // the first run of a size, then boundaries moved halfway towards where the last run's
  // block times say the work splits evenly.
  template <class Block>
  void run(int pieces, Block&& block) {
    using B = std::remove_reference_t<Block>;
    run_erased(
        pieces,
        [](void* b, int begin, int end, int w) {
          if constexpr (std::is_invocable_v<B&, int, int, int>)
            (*static_cast<B*>(b))(begin, end, w);
          else
            (*static_cast<B*>(b))(begin, end);
        },
        &block);
  }

 private:
  using Call = void (*)(void*, int, int, int);
  void run_erased(int pieces, Call call, void* block);
  void work(int worker);
  void run_block(int index);
  void partition(int pieces, int blocks);  // sets bounds_ for this run

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::atomic<unsigned> generation_{0};
  int pending_ = 0;       // blocks not finished in this run (under mutex_)
  bool stop_ = false;
  // The run in progress (written before generation_ moves on).
  Call call_ = nullptr;
  void* block_ = nullptr;
  int pieces_ = 0, blocks_ = 0;
  std::exception_ptr error_;
  // The partition: block w is [bounds_[w], bounds_[w + 1]); seconds_[w] its last time.
  Partition mode_;
  std::vector<int> bounds_, old_;
  std::vector<double> seconds_;
  int last_pieces_ = -1, last_blocks_ = 0;  // the size bounds_ was last computed for
};

}  // namespace omnitraj
