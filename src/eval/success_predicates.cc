#include "wbmppi/eval/success_predicates.h"

#include <algorithm>
#include <cmath>

#include "wbmppi/config/config_error.h"
#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {
namespace {

std::string Field(std::size_t i, const char* key) {
  return "field 'run.predicates[" + std::to_string(i) + "]." + key + "'";
}

int FindOrThrow(const mjModel* m, mjtObj type, const std::string& name, std::size_t i,
                const char* key) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    const int n = type == mjOBJ_SITE ? m->nsite : m->nbody;
    throw ConfigError(Field(i, key) + ": the plant model has no " +
                      (type == mjOBJ_SITE ? "site" : "body") + " '" + name + "'; it has " +
                      ModelNames(m, type, n));
  }
  return id;
}

std::string DefaultName(const SuccessPredicateConfig& c) {
  for (const auto& [name, kind] : PredicateKindNames()) {
    if (kind != c.kind) continue;
    std::string s = name;
    if (!c.site.empty()) s.append(" site ").append(c.site);
    if (!c.body.empty()) s.append(" ").append(c.body);
    if (c.kind == PredicateKind::kContact) s.append(" with ").append(c.other);
    if (c.kind == PredicateKind::kPhaseReached) s.append(" ").append(std::to_string(c.phase));
    return s;
  }
  return "predicate";
}

}  // namespace

SuccessPredicates::SuccessPredicates(const mjModel* m,
                                     const std::vector<SuccessPredicateConfig>& config,
                                     int root_body)
    : root_body_(root_body) {
  for (std::size_t i = 0; i < config.size(); ++i) {
    Item it;
    it.config = config[i];
    it.name = config[i].name.empty() ? DefaultName(config[i]) : config[i].name;
    const SuccessPredicateConfig& c = config[i];
    if (!c.site.empty()) it.site = FindOrThrow(m, mjOBJ_SITE, c.site, i, "site");
    if (!c.body.empty()) it.body = FindOrThrow(m, mjOBJ_BODY, c.body, i, "body");
    if (c.kind == PredicateKind::kContact && c.other != "world")
      it.other = FindOrThrow(m, mjOBJ_BODY, c.other, i, "other");
    if (c.kind == PredicateKind::kUpright && root_body < 0)
      throw ConfigError(Field(i, "kind") +
                        ": upright needs a floating base; this robot's root is fixed to the world");
    items_.push_back(std::move(it));
  }
}

bool SuccessPredicates::InSubtree(const mjModel* m, int body, int root) const {
  for (int b = body; b > 0; b = m->body_parentid[b])
    if (b == root) return true;
  return false;
}

void SuccessPredicates::Update(const mjModel* m, const mjData* d, double t, int phases_completed,
                               bool fell) {
  for (Item& it : items_) {
    const SuccessPredicateConfig& c = it.config;
    switch (c.kind) {
      case PredicateKind::kWithin: {
        const double* p = it.site >= 0 ? d->site_xpos + 3 * it.site : d->xpos + 3 * it.body;
        double s = 0;
        for (std::size_t k = 0; k < c.target.size(); ++k) s += std::pow(p[k] - c.target[k], 2);
        it.distance = std::sqrt(s);
        it.min_distance = std::min(it.min_distance, it.distance);
        it.inside = it.distance <= c.radius;
        if (!it.inside) {
          it.hold_start = -1;
        } else {
          if (it.hold_start < 0) it.hold_start = t;
          it.longest_hold = std::max(it.longest_hold, t - it.hold_start);
        }
        break;
      }
      case PredicateKind::kUpright:
        it.min_upright = std::min(it.min_upright, d->xmat[9 * root_body_ + 8]);
        break;
      case PredicateKind::kNoFall:
        it.fell = it.fell || fell;
        break;
      case PredicateKind::kPhaseReached:
        it.phases = std::max(it.phases, phases_completed);
        break;
      case PredicateKind::kContact: {
        it.contact_now = false;
        for (int k = 0; k < d->ncon && !it.contact_now; ++k) {
          const mjContact& con = d->contact[k];
          if (con.exclude) continue;
          const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
          const auto other = [&](int b) {
            return it.other < 0 ? m->body_weldid[b] == 0 : InSubtree(m, b, it.other);
          };
          it.contact_now =
              (InSubtree(m, b1, it.body) && other(b2)) || (InSubtree(m, b2, it.body) && other(b1));
        }
        it.contact_ever = it.contact_ever || it.contact_now;
        break;
      }
    }
  }
}

bool SuccessPredicates::Item::Met() const {
  switch (config.kind) {
    case PredicateKind::kWithin:
      switch (config.when) {
        case PredicateWhen::kEnd:
          return inside;
        case PredicateWhen::kAny:
          return min_distance <= config.radius;
        case PredicateWhen::kHold:
          return min_distance <= config.radius && longest_hold >= config.hold_s - 1e-9;
      }
      return false;
    case PredicateKind::kUpright:
      return min_upright >= config.min_upright;
    case PredicateKind::kNoFall:
      return !fell;
    case PredicateKind::kPhaseReached:
      return phases >= config.phase;
    case PredicateKind::kContact:
      return config.when == PredicateWhen::kEnd ? contact_now : contact_ever;
  }
  return false;
}

bool SuccessPredicates::AllMet() const {
  return std::all_of(items_.begin(), items_.end(), [](const Item& it) { return it.Met(); });
}

double SuccessPredicates::within_error() const {
  for (const Item& it : items_)
    if (it.config.kind == PredicateKind::kWithin) return it.distance;
  return -1;
}

std::vector<PredicateValue> SuccessPredicates::Values() const {
  std::vector<PredicateValue> out;
  for (const Item& it : items_) {
    PredicateValue v{it.name, it.Met(), 0};
    switch (it.config.kind) {
      case PredicateKind::kWithin:
        v.measure = it.config.when == PredicateWhen::kEnd   ? it.distance
                    : it.config.when == PredicateWhen::kAny ? it.min_distance
                                                            : it.longest_hold;
        break;
      case PredicateKind::kUpright:
        v.measure = it.min_upright;
        break;
      case PredicateKind::kNoFall:
        v.measure = it.fell ? 0 : 1;
        break;
      case PredicateKind::kPhaseReached:
        v.measure = it.phases;
        break;
      case PredicateKind::kContact:
        v.measure = (it.config.when == PredicateWhen::kEnd ? it.contact_now : it.contact_ever);
        break;
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace wbmppi
