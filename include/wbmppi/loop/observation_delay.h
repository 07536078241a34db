#pragma once
/// @file
/// The state a controller sees some plant steps late (plant.perturb.state_delay_s): a ring of
/// qpos/qvel pushed after every plant step. Allocation-free after construction.

#include <algorithm>
#include <vector>

namespace wbmppi {

class ObservationDelay {
 public:
  /// @param steps the delay in plant steps (>= 0); every slot starts as the given state.
  ObservationDelay(int steps, int nq, int nv, const double* qpos, const double* qvel)
      : slots_(steps + 1), nq_(nq), nv_(nv), ring_(static_cast<std::size_t>(slots_) * (nq + nv)) {
    for (int k = 0; k < slots_; ++k) {
      std::copy(qpos, qpos + nq, ring_.begin() + k * (nq + nv));
      std::copy(qvel, qvel + nv, ring_.begin() + k * (nq + nv) + nq);
    }
  }
  /// The state after a plant step.
  void Push(const double* qpos, const double* qvel) {
    pos_ = (pos_ + 1) % slots_;
    double* slot = ring_.data() + pos_ * (nq_ + nv_);
    std::copy(qpos, qpos + nq_, slot);
    std::copy(qvel, qvel + nv_, slot + nq_);
  }
  /// The state pushed `steps` pushes ago (the oldest slot; the newest when steps is 0).
  const double* qpos() const { return ring_.data() + ((pos_ + 1) % slots_) * (nq_ + nv_); }
  const double* qvel() const { return qpos() + nq_; }

 private:
  int slots_, nq_, nv_;
  std::vector<double> ring_;
  int pos_ = 0;  // the newest slot
};

}  // namespace wbmppi
