#include "wbmppi/task/goal_sequence.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wbmppi/config/config_error.h"
#include "wbmppi/task/body_terms.h"

namespace wbmppi {

GoalSequence::GoalSequence(std::vector<GoalPhase> phases, std::array<double, 2> box_target)
    : phases_(std::move(phases)), box_target_(box_target) {
  if (phases_.empty()) throw ConfigError("goal sequence: at least one phase is required");
  if (phases_[0].realign_distance > 0)
    throw ConfigError(
        "field 'task.goals[0].realign_distance': the first phase has no phase before it to go "
        "back to");
}

bool GoalSequence::uses_box() const {
  for (const auto& p : phases_)
    if (p.target == GoalTarget::kBox || p.done_when == DoneWhen::kBox || p.face == Facing::kPush)
      return true;
  return false;
}

std::array<double, 3> GoalSequence::Goal(const double* box) const {
  const GoalPhase& p = current();
  if (holding_to_settle()) return {settle_[0], settle_[1], p.position[2]};
  switch (p.target) {
    case GoalTarget::kBox:
      if (box) {
        const double dx = box_target_[0] - box[0], dy = box_target_[1] - box[1];
        const double n = std::hypot(dx, dy);
        const double ux = n > 1e-9 ? dx / n : 0.0, uy = n > 1e-9 ? dy / n : 0.0;
        return {box[0] - p.box_offset * ux - p.box_lateral * uy,
                box[1] - p.box_offset * uy + p.box_lateral * ux, p.position[2]};
      }
      break;
    case GoalTarget::kHold:
      return {hold_[0], hold_[1], p.position[2]};
    case GoalTarget::kFixed:
      break;
  }
  return {p.position[0], p.position[1], p.position[2]};
}

double GoalSequence::DoneDistance(const double* root, const double* box) const {
  if (current().done_when == DoneWhen::kBox) {
    if (!box) return std::numeric_limits<double>::infinity();
    return std::hypot(box[0] - box_target_[0], box[1] - box_target_[1]);
  }
  if (current().face == Facing::kHeading) {
    const double error =
        std::remainder(BodyTerms::Yaw(root + 3) - current().heading_rad(), 2 * M_PI);
    if (std::abs(error) * 180 / M_PI >= current().heading_threshold)
      return std::numeric_limits<double>::infinity();
  }
  const auto g = Goal(box);
  return std::hypot(root[0] - g[0], root[1] - g[1]);
}

void GoalSequence::Jump(int index) {
  index_ = std::clamp(index, 0, size() - 1);
  reached_time_ = -1;
  within_since_ = -1;
  started_ = false;  // the next Update captures the hold position anew
}

void GoalSequence::SetPosition(int index, double x, double y) {
  if (index < 0 || index >= size()) return;
  phases_[index].position[0] = x;
  phases_[index].position[1] = y;
  if (index == index_) reached_time_ = within_since_ = -1;
}

void GoalSequence::Navigate(double x, double y) {
  int walk = -1;
  for (int i = index_; i < size() && walk < 0; ++i)
    if (phases_[i].gait != GaitKind::kStand) walk = i;
  for (int i = index_ - 1; i >= 0 && walk < 0; --i)
    if (phases_[i].gait != GaitKind::kStand) walk = i;
  if (walk >= 0 && walk != index_) Jump(walk);
  for (int i = index_; i < size(); ++i)
    if (phases_[i].target == GoalTarget::kFixed) SetPosition(i, x, y);
}

bool GoalSequence::LostTheBox(const double* root, const double* box) const {
  const double d = current().realign_distance;
  if (d <= 0 || !box || reached_time_ >= 0) return false;
  const double dx = box_target_[0] - box[0], dy = box_target_[1] - box[1];
  const double n = std::hypot(dx, dy);
  if (n < 1e-9) return false;
  const double ux = dx / n, uy = dy / n;
  const double rx = root[0] - box[0], ry = root[1] - box[1];
  // along: ahead of the box (> 0) or behind it; left: to the left of the push line.
  const double along = rx * ux + ry * uy, left = ry * ux - rx * uy;
  return along > -d || std::abs(left - current().box_lateral) > d;
}

void GoalSequence::Update(const double* root, const double* box, double t) {
  if (!started_) {
    hold_ = {root[0], root[1]};
    started_ = true;
  }
  if (LostTheBox(root, box)) {
    --index_;
    reached_time_ = within_since_ = -1;
    hold_ = {root[0], root[1]};
  }
  for (;;) {
    if (reached_time_ < 0) {
      if (DoneDistance(root, box) >= current().threshold) {
        within_since_ = -1;
      } else if (within_since_ < 0) {
        within_since_ = t;
        settle_ = {root[0], root[1]};
      }
      if (within_since_ >= 0 && t - within_since_ >= current().settle_s) reached_time_ = t;
    }
    if (index_ + 1 >= size()) return;
    if (reached_time_ < 0 || t - reached_time_ < current().dwell_s) return;
    ++index_;
    reached_time_ = -1;
    within_since_ = -1;
    hold_ = {root[0], root[1]};
  }
}

}  // namespace wbmppi
