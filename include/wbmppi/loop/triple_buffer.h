#pragma once
/// @file
/// Lock-free hand-over of the newest value from one writer thread to one reader thread.

#include <atomic>
#include <utility>

namespace wbmppi {

/// Three slots: the writer fills back(), Publish() swaps it with the middle slot; the reader's
/// Fetch() swaps the middle slot with its front slot if something new was published. Neither side
/// ever waits, and neither sees a slot the other is using. Nothing is copied after construction:
/// slots change hands by index, and the writer writes into back() in place (for a value whose
/// shape never changes, without allocating). Exactly one writer and one reader thread.
template <class T>
class TripleBuffer {
 public:
  explicit TripleBuffer(const T& initial) : slots_{initial, initial, initial} {}

  /// Writer: the slot to fill.
  T& back() { return slots_[back_]; }
  /// Writer: makes back() the newest value.
  void Publish() {
    const int old = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = old & kIndex;
  }

  /// Reader: takes the newest published value, if any; returns true if front() changed.
  bool Fetch() {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    const int old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    return true;
  }
  /// Reader: the value taken by the last successful Fetch() (initially `initial`).
  const T& front() const { return slots_[front_]; }

 private:
  static constexpr int kIndex = 3;
  static constexpr int kFresh = 4;
  T slots_[3];
  int back_ = 0;                // writer only
  int front_ = 1;               // reader only
  std::atomic<int> middle_{2};  // shared: slot index | kFresh
};

}  // namespace wbmppi
