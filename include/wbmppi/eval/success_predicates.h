#pragma once
/// @file
/// Success as the task defines it (`run.success: predicates`): a list of predicates over the
/// plant's true state, each evaluated once per control step and reported with its value.

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "wbmppi/config/fields.h"

namespace wbmppi {

/// What a predicate asks of the run.
enum class PredicateKind {
  kWithin,        ///< a body's or site's position within `radius` of `target` (when: end/any/hold)
  kUpright,       ///< the root's z axis keeps a world z component >= min_upright at every step
  kNoFall,        ///< the run's fall rule (run.fall_height, run.min_upright) never triggered
  kPhaseReached,  ///< at least `phase` goal phases completed
  kContact,       ///< a geom of `body`'s subtree touches one of `other`'s subtree (when: end/any)
};

inline const EnumNames<PredicateKind>& PredicateKindNames() {
  static const EnumNames<PredicateKind> names = {{"within", PredicateKind::kWithin},
                                                 {"upright", PredicateKind::kUpright},
                                                 {"no_fall", PredicateKind::kNoFall},
                                                 {"phase_reached", PredicateKind::kPhaseReached},
                                                 {"contact", PredicateKind::kContact}};
  return names;
}

/// When a within or contact predicate must hold.
enum class PredicateWhen {
  kEnd,   ///< at the run's last control step
  kAny,   ///< at some control step
  kHold,  ///< without a break for at least hold_s (within only)
};

inline const EnumNames<PredicateWhen>& PredicateWhenNames() {
  static const EnumNames<PredicateWhen> names = {
      {"end", PredicateWhen::kEnd}, {"any", PredicateWhen::kAny}, {"hold", PredicateWhen::kHold}};
  return names;
}

/// One entry of `run.predicates`.
struct SuccessPredicateConfig {
  PredicateKind kind = PredicateKind::kWithin;
  std::string name;  ///< reported name; "" = derived from kind and body/site
  std::string body;  ///< within: the body whose origin is tested; contact: one side (subtree)
  std::string site;  ///< within: the site tested instead of a body
  /// within: the target, world frame [m]: (x, y) compares horizontally, (x, y, z) in 3-D.
  std::vector<double> target;
  double radius = 0.1;  ///< within [m]
  PredicateWhen when = PredicateWhen::kEnd;
  double hold_s = 1.0;          ///< when: hold [s]
  double min_upright = 0.5;     ///< upright: cos of the largest tilt allowed
  int phase = 1;                ///< phase_reached: phases completed at least
  std::string other = "world";  ///< contact: the other side (subtree; "world" = static geoms)
};

template <class V>
void Visit(V& v, SuccessPredicateConfig& c) {
  v.Enum("kind", c.kind, PredicateKindNames());
  v.String("name", c.name);
  v.String("body", c.body);
  v.String("site", c.site);
  v.Doubles("target", c.target, 0, 3, -1e4, 1e4);
  v.Double("radius", c.radius, 1e-4, 100.0);
  v.Enum("when", c.when, PredicateWhenNames());
  v.Double("hold_s", c.hold_s, 0.0, 1e4);
  v.Double("min_upright", c.min_upright, -1.0, 1.0);
  v.Int("phase", c.phase, 1, 10000);
  v.String("other", c.other);
  const bool within = c.kind == PredicateKind::kWithin, contact = c.kind == PredicateKind::kContact;
  if (within && c.body.empty() == c.site.empty())
    v.Fail("body", "within: name exactly one of body and site");
  if (within && c.target.size() != 2 && c.target.size() != 3)
    v.Fail("target", "has " + std::to_string(c.target.size()) +
                         " entries; within needs 2 (x, y: horizontal) or 3 (x, y, z) [m]");
  if (contact && c.body.empty()) v.Fail("body", "is required by a contact predicate");
  if (contact && !c.site.empty()) v.Fail("site", "applies only to within");
  if (contact && c.when == PredicateWhen::kHold)
    v.Fail("when", "'hold' applies only to within (contact allows end, any)");
  if (!within && !contact && (!c.body.empty() || !c.site.empty() || !c.target.empty()))
    v.Fail("kind", "takes no body, site or target (only within and contact do)");
}

/// One predicate's outcome (summary.json "predicates").
struct PredicateValue {
  std::string name;
  bool value = false;  ///< held as asked
  /// within: distance [m] at the end (end), the least (any) or the longest hold [s] (hold);
  /// upright: the least upright value; phase_reached: phases completed; contact: 1 if made;
  /// no_fall: 1 if no fall.
  double measure = 0;
};

/// Evaluates `run.predicates` on the plant's model. Setup resolves every name and throws
/// ConfigError naming `run.predicates[i].<field>` and what the model has; Update() is
/// allocation-free.
class SuccessPredicates {
 public:
  /// @param root_body the robot's root body (upright), -1 if it has none (a fixed base).
  SuccessPredicates(const mjModel* m, const std::vector<SuccessPredicateConfig>& config,
                    int root_body);

  /// After a control step at time t [s]: the plant's state, phases completed so far and whether
  /// the run's fall rule triggered.
  void Update(const mjModel* m, const mjData* d, double t, int phases_completed, bool fell);

  /// True if every predicate would be met were the run to end now.
  bool AllMet() const;
  /// The first within predicate's current distance [m] (the run's "final error"), or -1.
  double within_error() const;
  /// Every predicate's outcome as it stands.
  std::vector<PredicateValue> Values() const;
  int size() const { return static_cast<int>(items_.size()); }

 private:
  struct Item {
    SuccessPredicateConfig config;
    std::string name;
    int body = -1, site = -1, other = -1;  // ids; other -1 = world (static geoms)
    double distance = 0, min_distance = 1e300;
    bool inside = false;
    double hold_start = -1, longest_hold = 0;
    double min_upright = 1;
    int phases = 0;
    bool contact_now = false, contact_ever = false;
    bool fell = false;
    bool Met() const;
  };
  bool InSubtree(const mjModel* m, int body, int root) const;
  std::vector<Item> items_;
  int root_body_ = -1;
};

}  // namespace wbmppi
