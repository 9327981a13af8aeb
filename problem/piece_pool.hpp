// Pieces evaluated on several threads with a fixed partition: worker w always takes the same
// contiguous block of pieces, so which thread computes a piece never depends on timing, and
// callers that keep one partial result per piece and sum them in piece order get the same
// bits for any thread count. The workers live as long as the pool; a run wakes them, the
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
  // threads: 1 = no workers (run() calls the block on the caller); 0 = one per core.
  explicit PiecePool(int threads);
  ~PiecePool();
  PiecePool(const PiecePool&) = delete;
  PiecePool& operator=(const PiecePool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  // The threads setting resolved: 0 -> the number of cores (at least 1).
  static int resolve(int threads);

  // Calls block(begin, end) or block(begin, end, w) for contiguous blocks covering
  // [0, pieces): block w is [w * pieces / n, (w + 1) * pieces / n) for n = min(threads(),
  // pieces) blocks, and no two blocks of a run share w (< threads()), so w may index
  // per-thread scratch.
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
  void run_block(int index, int blocks);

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
};

}  // namespace omnitraj
