// The open list of the path search: a 4-ary min-heap of cells by key (f's bits above the cell
// index, so equal f go by index: the same order on every platform) that holds each cell at
// most once and lowers a cell's key in place. A heap of (f, cell) pushes with stale entries
// skipped on pop held about four entries per expanded cell on the paper's maps, and sifting
// them took most of the search's time.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace omnitraj {

class IndexedHeap {
 public:
  // Cells 0 .. cells - 1; `position` has a slot per cell and need not be cleared: a cell's
  // slot is read only after the caller has pushed it (the caller knows which cells it pushed).
  explicit IndexedHeap(std::uint32_t* position) : position_(position) { heap_.reserve(1 << 16); }

  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }

  // Inserts a cell not in the heap.
  void push(float f, std::uint32_t cell) {
    heap_.push_back(key(f, cell));
    up(heap_.size() - 1);
  }
  // Lowers the key of a cell in the heap to f (f below its key).
  void decrease(float f, std::uint32_t cell) { heap_[position_[cell]] = key(f, cell), up(position_[cell]); }

  // Removes and returns the cell of the smallest key; the heap must not be empty.
  std::uint32_t pop() {
    const auto cell = static_cast<std::uint32_t>(heap_.front());
    const std::uint64_t last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      heap_.front() = last;
      down(0);
    }
    return cell;
  }

 private:
  static std::uint64_t key(float f, std::uint32_t cell) {  // f >= 0: bits order as f
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    return (static_cast<std::uint64_t>(bits) << 32) | cell;
  }
  void place(std::size_t i, std::uint64_t k) {
    heap_[i] = k;
    position_[static_cast<std::uint32_t>(k)] = static_cast<std::uint32_t>(i);
  }
  void up(std::size_t i) {
    const std::uint64_t k = heap_[i];
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (heap_[parent] <= k) break;
      place(i, heap_[parent]);
      i = parent;
    }
    place(i, k);
  }
  void down(std::size_t i) {
    const std::uint64_t k = heap_[i];
    const std::size_t n = heap_.size();
    while (true) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t best = first;
      const std::size_t end = std::min(first + 4, n);
      for (std::size_t c = first + 1; c < end; ++c)
        if (heap_[c] < heap_[best]) best = c;
      if (heap_[best] >= k) break;
      place(i, heap_[best]);
      i = best;
    }
    place(i, k);
  }

  std::vector<std::uint64_t> heap_;
  std::uint32_t* position_;
};

}  // namespace omnitraj
