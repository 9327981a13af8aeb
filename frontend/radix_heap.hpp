// The open list of jump point search: a radix heap (Ahuja, Mehlhorn, Orlin and Tarjan, 1990)
// on f quantised to 1/1024 cell, over an exact heap for the entries of the lowest key.
//
// A push is an append to one of 65 buckets, chosen by the highest bit in which its key differs
// from the last key taken. Only the entries of the last key are kept as a heap, ordered exactly
// by Entry's operator<, and a key below the last goes there too. So the entries come out in the
// order one heap of all of them would give, without sifting through the whole list on every
// pop (a 4-ary heap of jump points spent much of its time on cache misses in that sift). A*
// with a consistent heuristic takes f in order, so its pushes are at least the last key but by
// rounding, and the exact heap stays small.
//
// Entries are not changed in place: a caller whose f drops pushes again and skips the older
// entry when it comes out.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

namespace omnitraj {

class RadixHeap {
 public:
  // f, then (equal f) the lower h (nearer the goal), then the lower id (the older node); f
  // and h are never negative.
  struct Entry {
    double f;
    float h;
    std::uint32_t id;
    // f and h are not negative, so their bits order as the numbers do: two integer compares
    // without branches (which of f, h or id decides is not predictable).
    bool operator<(const Entry& o) const {
      const std::uint64_t a = f_bits(), b = o.f_bits(), x = rest(), y = o.rest();
      return (a < b) | ((a == b) & (x < y));
    }
    std::uint64_t f_bits() const {
      std::uint64_t b;
      std::memcpy(&b, &f, sizeof b);
      return b;
    }
    std::uint64_t rest() const {
      std::uint32_t b;
      std::memcpy(&b, &h, sizeof b);
      return std::uint64_t{b} << 32 | id;
    }
  };

  // Empties the heap; keys count from f0 (the lowest f to come, e.g. the start's).
  void reset(double f0) {
    for (auto& b : buckets_) b.clear();
    occupied_ = 0;
    f0_ = f0;
    last_ = 0;
  }
  bool empty() const { return occupied_ == 0; }

  void push(const Entry& e) {
    // A key below the last one (rounding, or pop() has refilled bucket 0 early) belongs with
    // the last key's entries, which are kept in exact order.
    const std::uint64_t k = std::max(key(e.f), last_);
    const int b = bucket(k);
    buckets_[b].push_back(e);
    occupied_ |= std::uint64_t{1} << b;
    if (b == 0) std::push_heap(buckets_[0].begin(), buckets_[0].end(), Later{});
  }
  // The least entry; the heap must not be empty.
  Entry pop() {
    auto& top = buckets_[0];
    if (top.empty()) refill();
    std::pop_heap(top.begin(), top.end(), Later{});
    const Entry e = top.back();
    top.pop_back();
    if (top.empty()) {
      occupied_ &= ~std::uint64_t{1};
      if (occupied_) refill();  // so that peek() sees the next entry
    }
    return e;
  }
  // The entry pop() returns next if nothing is pushed before it (null when empty).
  const Entry* peek() const { return buckets_[0].empty() ? nullptr : &buckets_[0].front(); }

 private:
  struct Later {
    bool operator()(const Entry& a, const Entry& b) const { return b < a; }
  };
  static constexpr double kScale = 1024.0;  // keys per cell of f

  // Monotone in f; f beyond 2^63 / kScale cells shares the last key (and is ordered exactly
  // in bucket 0 when its turn comes).
  std::uint64_t key(double f) const {
    const double q = (f - f0_) * kScale;
    return q > 0.0 ? static_cast<std::uint64_t>(std::min(q, 9.0e18)) : 0;
  }
  int bucket(std::uint64_t k) const { return k == last_ ? 0 : 64 - __builtin_clzll(k ^ last_); }
  // Bucket 0 is empty: the lowest key of the lowest other bucket becomes the last key, and that
  // bucket's entries move down (each differs from the new last key in a lower bit than before).
  void refill() {
    const int b = __builtin_ctzll(occupied_);
    auto& from = buckets_[b];
    std::uint64_t low = ~std::uint64_t{0};
    for (const Entry& e : from) low = std::min(low, key(e.f));
    last_ = low;
    for (const Entry& e : from) {
      const int nb = bucket(key(e.f));
      buckets_[nb].push_back(e);
      occupied_ |= std::uint64_t{1} << nb;
    }
    from.clear();
    occupied_ &= ~(std::uint64_t{1} << b);
    std::make_heap(buckets_[0].begin(), buckets_[0].end(), Later{});
  }

  std::array<std::vector<Entry>, 65> buckets_;
  std::uint64_t occupied_ = 0;  // bit b: bucket b is not empty
  double f0_ = 0.0;
  std::uint64_t last_ = 0;  // the key of bucket 0's entries
};

}  // namespace omnitraj
