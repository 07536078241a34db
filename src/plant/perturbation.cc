#include "wbmppi/plant/perturbation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "wbmppi/config/config_error.h"
#include "wbmppi/plant/contact_pairs.h"
#include "wbmppi/plant/scene.h"

namespace wbmppi {

namespace {

std::string Field(const char* name) { return std::string("field 'plant.perturb.") + name + "'"; }

}  // namespace

bool IsGroundGeom(const mjModel* m, int g) {
  const char* name = mj_id2name(m, mjOBJ_GEOM, g);
  if (!name) return false;
  if (!std::strcmp(name, "floor") || !std::strcmp(name, "terrain")) return true;
  if (std::strncmp(name, "step", 4) || !name[4]) return false;
  for (const char* c = name + 4; *c; ++c)
    if (*c < '0' || *c > '9') return false;
  return true;
}

void AddPointMass(mjModel* m, int b, double mass, const double p[3]) {
  const double M = m->body_mass[b];
  const double* c = m->body_ipos + 3 * b;
  double com[3];
  for (int i = 0; i < 3; ++i) com[i] = (M * c[i] + mass * p[i]) / (M + mass);
  // Inertia tensor about the old centre, in the body frame: R diag(I) R'.
  double R[9], D[9] = {0}, RD[9], I[9];
  mju_quat2Mat(R, m->body_iquat + 4 * b);
  for (int i = 0; i < 3; ++i) D[4 * i] = m->body_inertia[3 * b + i];
  mju_mulMatMat(RD, R, D, 3, 3, 3);
  mju_mulMatMatT(I, RD, R, 3, 3, 3);
  // Parallel axis terms of the body (moved by c - com) and of the point mass (at p - com).
  auto add = [&](double w, const double* at) {
    double r[3];
    for (int i = 0; i < 3; ++i) r[i] = at[i] - com[i];
    const double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) I[3 * i + j] += w * ((i == j ? rr : 0.0) - r[i] * r[j]);
  };
  add(M, c);
  add(mass, p);
  double eigval[3], eigvec[9], quat[4];
  mju_eig3(eigval, eigvec, quat, I);
  m->body_mass[b] = M + mass;
  mju_copy3(m->body_ipos + 3 * b, com);
  mju_copy3(m->body_inertia + 3 * b, eigval);
  mju_copy4(m->body_iquat + 4 * b, quat);
}

bool ChangesModel(const PerturbConfig& p) {
  return p.payload_kg > 0 || p.mass_scale != 1 || p.kp_scale != 1 || p.force_limit_scale != 1 ||
         p.damping_scale != 1 || p.frictionloss_scale != 1 || p.floor_friction >= 0 ||
         p.object_friction >= 0;
}

void ApplyPerturbation(mjModel* m, int root_body, const PerturbConfig& p, const char* what) {
  if (!ChangesModel(p)) return;
  if (p.mass_scale != 1)
    for (int b = 1; b < m->nbody; ++b) {
      m->body_mass[b] *= p.mass_scale;
      for (int i = 0; i < 3; ++i) m->body_inertia[3 * b + i] *= p.mass_scale;
    }
  if (p.payload_kg > 0) AddPointMass(m, root_body, p.payload_kg, p.payload_offset.data());
  for (int i = 0; i < m->nu; ++i) {
    m->actuator_gainprm[mjNGAIN * i] *= p.kp_scale;
    if (m->actuator_biastype[i] == mjBIAS_AFFINE)
      m->actuator_biasprm[mjNBIAS * i + 1] *= p.kp_scale;
    if (m->actuator_forcelimited[i]) {
      m->actuator_forcerange[2 * i] *= p.force_limit_scale;
      m->actuator_forcerange[2 * i + 1] *= p.force_limit_scale;
    }
  }
  for (int i = 0; i < m->nv; ++i) {
    m->dof_damping[i] *= p.damping_scale;
    m->dof_frictionloss[i] *= p.frictionloss_scale;
  }
  int top = 0;
  for (int g = 0; g < m->ngeom; ++g) top = std::max(top, m->geom_priority[g]);
  if (p.floor_friction >= 0) {
    int ground = 0;
    for (int g = 0; g < m->ngeom; ++g) {
      if (!IsGroundGeom(m, g)) continue;
      m->geom_friction[3 * g] = p.floor_friction;
      m->geom_priority[g] = top + 1;
      ++ground;
    }
    if (!ground)
      throw ConfigError(Field("floor_friction") + ": the " + what +
                        " model has no ground geom (named floor, terrain or stepI)");
    const int pair = mj_name2id(m, mjOBJ_PAIR, kSceneBoxFloorPair);
    if (pair >= 0) {
      m->pair_friction[5 * pair] = p.floor_friction;
      m->pair_friction[5 * pair + 1] = p.floor_friction;
    }
  }
  if (p.object_friction >= 0) {
    const int box = mj_name2id(m, mjOBJ_BODY, kSceneBoxName);
    if (box < 0)
      throw ConfigError(Field("object_friction") + ": the " + what + " model has no body '" +
                        kSceneBoxName + "'");
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != box) continue;
      m->geom_friction[3 * g] = p.object_friction;
      m->geom_priority[g] = top + 2;
    }
  }
  RefreshDeclaredPairs(m);  // a planner model's declared contacts follow its geoms
  DataPtr d(mj_makeData(m));
  mj_setConst(m, d.get());
}

std::vector<PerturbConfig> DrawPerturbations(const RobustConfig& r) {
  // SplitMix64 over (seed, model, quantity): portable, unlike <random>'s distributions.
  auto uniform = [&](int model, int quantity) {
    std::uint64_t z = r.seed + 0x9e3779b97f4a7c15ULL * (1 + 16 * static_cast<std::uint64_t>(model) +
                                                        static_cast<std::uint64_t>(quantity));
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  };
  auto draw = [&](const std::vector<double>& range, int model, int quantity) {
    return range[0] + (range[1] - range[0]) * uniform(model, quantity);
  };
  std::vector<PerturbConfig> out(r.models);
  for (int m = r.include_nominal ? 1 : 0; m < r.models; ++m) {
    PerturbConfig& p = out[m];
    p.payload_kg = draw(r.payload_kg, m, 0);
    p.mass_scale = draw(r.mass_scale, m, 1);
    p.kp_scale = draw(r.kp_scale, m, 2);
    p.damping_scale = draw(r.damping_scale, m, 3);
    p.floor_friction = r.floor_friction[0] < 0 ? -1.0 : draw(r.floor_friction, m, 4);
  }
  return out;
}

std::vector<ModelPtr> MakeRobustModels(const mjModel* model, int root_body,
                                       const RobustConfig& robust) {
  std::vector<ModelPtr> out;
  for (const PerturbConfig& p : DrawPerturbations(robust)) {
    out.emplace_back(mj_copyModel(nullptr, model));
    ApplyPerturbation(out.back().get(), root_body, p, "planner");
  }
  return out;
}

int DelaySteps(double delay_s, double dt, const char* field) {
  const long n = std::lround(delay_s / dt);
  if (std::abs(n * dt - delay_s) > 1e-9)
    throw ConfigError(Field(field) + ": " + std::to_string(delay_s) +
                      " s is not a whole number of plant steps of " + std::to_string(dt) + " s");
  return static_cast<int>(n);
}

}  // namespace wbmppi
