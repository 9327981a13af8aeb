// Pieces evaluated on several threads in contiguous blocks, block w on worker w. Callers keep
// one partial result per piece and sum them in piece order, so they get the same bits for
// any thread count and any partition. The partition is even, or (with a Balance) moves
// between runs of the same size towards equal block times, measured: the pieces of a
// trajectory differ in cost (samples in open space skip the attitude), and an even split
// left one thread waiting. The workers live as long as the pool; between runs they poll for
// up to 5 ms of their own time before they sleep (runs come back to back in a solve). The
// calling thread takes the first block itself, and run() returns when every worker has
// finished its block or seen that it has none, rethrowing the first exception a block
// threw. run() does not allocate.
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

  // A balanced partition's state, one per kind of run that a caller repeats (the pieces of
  // an objective, say): the last boundaries and block times.
  class Balance {
   public:
    explicit Balance(const PiecePool& pool);

   private:
    friend class PiecePool;
    std::vector<int> bounds, old;
    std::vector<double> seconds;
    int last_pieces = -1, last_blocks = 0;  // the size `bounds` was last computed for
  };

  // Calls block(begin, end) or block(begin, end, w) for n = min(threads(), pieces) non-empty
  // contiguous blocks covering [0, pieces) in order, w = 0 .. n-1 (so w may index per-thread
  // scratch). Without a Balance block w is [w * pieces / n, (w + 1) * pieces / n). With one,
  // the same on its first run of a size, then boundaries moved halfway towards where its last
  // run's block times say the work splits evenly.
  template <class Block>
  void run(int pieces, Block&& block) {
    run_erased(pieces, nullptr, trampoline<std::remove_reference_t<Block>>, &block);
  }
  template <class Block>
  void run(int pieces, Balance& balance, Block&& block) {
    run_erased(pieces, &balance, trampoline<std::remove_reference_t<Block>>, &block);
  }

 private:
  using Call = void (*)(void*, int, int, int);
  template <class B>
  static void trampoline(void* b, int begin, int end, int w) {
    if constexpr (std::is_invocable_v<B&, int, int, int>)
      (*static_cast<B*>(b))(begin, end, w);
    else
      (*static_cast<B*>(b))(begin, end);
  }
  void run_erased(int pieces, Balance* balance, Call call, void* block);
  void work(int worker);
  void run_block(int index);
  void partition(int pieces, int blocks, Balance* balance);  // sets bounds_ for this run

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::atomic<unsigned> generation_{0};
  std::atomic<int> pending_{0};  // workers that have not acknowledged this run
  bool stop_ = false;
  // The run in progress (written before generation_ moves on): block w is
  // [bounds_[w], bounds_[w + 1]); its time goes to seconds_[w] when seconds_ is set.
  Call call_ = nullptr;
  void* block_ = nullptr;
  int pieces_ = 0, blocks_ = 0;
  const int* bounds_ = nullptr;
  double* seconds_ = nullptr;
  std::vector<int> even_;  // the even partition's boundaries
  std::exception_ptr error_;
};

}  // namespace omnitraj
