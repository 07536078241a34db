#include "wbmppi/task/walk_residual.h"

namespace wbmppi {

int ResidualSize(WalkResidual r) {
  switch (r) {
    case WalkResidual::kBasePosition:
      return 3;
    case WalkResidual::kOrientation:
    case WalkResidual::kForwardVelocity:
    case WalkResidual::kUpright:
    case WalkResidual::kSiteHeight:
      return 1;
    case WalkResidual::kSitePosition:
    case WalkResidual::kComVelocity:
    case WalkResidual::kBodyPosition:
      return 3;
    case WalkResidual::kBoxPosition:
    case WalkResidual::kComOverFeet:
    case WalkResidual::kCapturePoint:
    case WalkResidual::kBoxVelocity:
    case WalkResidual::kBoxRestPosition:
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
    case WalkResidual::kJointAcceleration:
      return kPerJoint;
    case WalkResidual::kFootClearance:
      return kPerFoot;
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
    case WalkResidual::kComVelocity:
    case WalkResidual::kCapturePoint:
      return TermSet::kBody;
    case WalkResidual::kJointPosition:
    case WalkResidual::kControl:
    case WalkResidual::kJointVelocity:
    case WalkResidual::kEffort:
    case WalkResidual::kPosture:
    case WalkResidual::kFootClearance:
    case WalkResidual::kJointAcceleration:
      return TermSet::kLegs;
    case WalkResidual::kBoxPosition:
    case WalkResidual::kPushAlignment:
    case WalkResidual::kBoxVelocity:
    case WalkResidual::kBoxRestPosition:
      return TermSet::kBox;
    case WalkResidual::kSiteHeight:
    case WalkResidual::kSitePosition:
    case WalkResidual::kBodyPosition:
      return TermSet::kSite;
  }
  return TermSet::kBody;
}

int SiteResidual(WalkResidual kind, int id, const double* target, const mjData* d, double* r) {
  const double* p = (kind == WalkResidual::kBodyPosition ? d->xpos : d->site_xpos) + 3 * id;
  if (kind == WalkResidual::kSiteHeight) {
    r[0] = p[2] - target[0];
    return 1;
  }
  if (kind == WalkResidual::kSitePosition || kind == WalkResidual::kBodyPosition) {
    for (int i = 0; i < 3; ++i) r[i] = p[i] - target[i];
    return 3;
  }
  return 0;
}

}  // namespace wbmppi
