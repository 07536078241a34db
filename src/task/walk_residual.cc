#include "wbmppi/task/walk_residual.h"

namespace wbmppi {

int ResidualSize(WalkResidual r) {
  switch (r) {
    case WalkResidual::kBasePosition:
      return 3;
    case WalkResidual::kOrientation:
    case WalkResidual::kForwardVelocity:
    case WalkResidual::kUpright:
      return 1;
    case WalkResidual::kBoxPosition:
    case WalkResidual::kComOverFeet:
      return 2;
    case WalkResidual::kPushAlignment:
      return 1;
    case WalkResidual::kBodyVelocity:
      return 5;
    case WalkResidual::kJointPosition:
    case WalkResidual::kControl:
    case WalkResidual::kJointVelocity:
    case WalkResidual::kEffort:
    case WalkResidual::kPosture:
      return kLegJoints;
  }
  return 0;
}

TermSet TermSetOf(WalkResidual r) {
  switch (r) {
    case WalkResidual::kBasePosition:
    case WalkResidual::kOrientation:
    case WalkResidual::kForwardVelocity:
    case WalkResidual::kBodyVelocity:
    case WalkResidual::kUpright:
    case WalkResidual::kComOverFeet:
      return TermSet::kBody;
    case WalkResidual::kJointPosition:
    case WalkResidual::kControl:
    case WalkResidual::kJointVelocity:
    case WalkResidual::kEffort:
    case WalkResidual::kPosture:
      return TermSet::kLegs;
    case WalkResidual::kBoxPosition:
    case WalkResidual::kPushAlignment:
      return TermSet::kBox;
  }
  return TermSet::kBody;
}

}  // namespace wbmppi
