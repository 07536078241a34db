#include "wbmppi/plant/contact_pairs.h"

#include <algorithm>
#include <cstring>
#include <set>
#include <sstream>
#include <utility>

#include "wbmppi/config/config_error.h"
#include "wbmppi/plant/scene.h"

namespace wbmppi {

namespace {

// Name prefix of the pairs LoadSceneWithContacts adds (the model's own pairs keep their names).
constexpr const char* kDeclaredPrefix = "wbmppi_contact_";

bool InSubtree(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b])
    if (b == root) return true;
  return root == 0;
}

// The geoms a selector names (see ContactPairConfig).
std::vector<int> Select(const mjModel* m, const std::string& selector, const std::string& what,
                        const std::string& field) {
  std::vector<int> geoms;
  const std::string prefix = "subtree:";
  if (selector.compare(0, prefix.size(), prefix) == 0) {
    const std::string body = selector.substr(prefix.size());
    const int root = mj_name2id(m, mjOBJ_BODY, body.c_str());
    if (root < 0)
      throw ConfigError(field + ": " + what + " model has no body '" + body +
                        "' (bodies: " + ModelNames(m, mjOBJ_BODY, m->nbody) + ")");
    for (int g = 0; g < m->ngeom; ++g)
      if (InSubtree(m, m->geom_bodyid[g], root)) geoms.push_back(g);
    return geoms;
  }
  const int geom = mj_name2id(m, mjOBJ_GEOM, selector.c_str());
  if (geom >= 0) return {geom};
  const int body = mj_name2id(m, mjOBJ_BODY, selector.c_str());
  if (body < 0)
    throw ConfigError(field + ": " + what + " model has no geom or body '" + selector +
                      "' (geoms: " + ModelNames(m, mjOBJ_GEOM, m->ngeom) +
                      "; bodies: " + ModelNames(m, mjOBJ_BODY, m->nbody) + "; or subtree:BODY)");
  for (int g = 0; g < m->body_geomnum[body]; ++g) geoms.push_back(m->body_geomadr[body] + g);
  return geoms;
}

// MuJoCo's dynamic filters for a geom pair on different bodies b1 < b2 (engine_collision_driver:
// bitmask, same weld body, parent filter, excluded body pairs).
bool DynamicallyCollides(const mjModel* m, int g1, int g2) {
  const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
  if (!(m->geom_contype[g1] & m->geom_conaffinity[g2]) &&
      !(m->geom_contype[g2] & m->geom_conaffinity[g1]))
    return false;
  const int w1 = m->body_weldid[b1], w2 = m->body_weldid[b2];
  if (w1 == w2) return false;
  const bool filter_parent = !(m->opt.disableflags & mjDSBL_FILTERPARENT);
  if (filter_parent && w1 != 0 && w2 != 0 &&
      (w1 == m->body_weldid[m->body_parentid[w2]] || w2 == m->body_weldid[m->body_parentid[w1]]))
    return false;
  for (int e = 0; e < m->nexclude; ++e) {
    const int s = m->exclude_signature[e];
    const int lo = (s >> 16) - 1, hi = (s & 0xFFFF) - 1;
    if ((lo == b1 && hi == b2) || (lo == b2 && hi == b1)) return false;
  }
  return true;
}

bool IsDeclared(const mjModel* m, int p) {
  const char* name = mj_id2name(m, mjOBJ_PAIR, p);
  return name && !std::strncmp(name, kDeclaredPrefix, std::strlen(kDeclaredPrefix));
}

bool CoveredByOwnPair(const mjModel* m, int g1, int g2) {
  for (int p = 0; p < m->npair; ++p) {
    if (IsDeclared(m, p)) continue;
    if ((m->pair_geom1[p] == g1 && m->pair_geom2[p] == g2) ||
        (m->pair_geom1[p] == g2 && m->pair_geom2[p] == g1))
      return true;
  }
  return false;
}

int Signature(const mjModel* m, int g1, int g2) {
  const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
  return ((std::min(b1, b2) + 1) << 16) + std::max(b1, b2) + 1;
}

// Pair p's contact parameters as MuJoCo combines them for a dynamic contact of its two geoms
// (mj_contactParam): the higher priority geom's, else max condim and friction, solmix-weighted
// solref (element-wise min when either is in direct form) and solimp; margin and gap the maximum.
void CombineParameters(mjModel* m, int p) {
  const int g1 = m->pair_geom1[p], g2 = m->pair_geom2[p];
  m->pair_margin[p] = std::max(m->geom_margin[g1], m->geom_margin[g2]);
  m->pair_gap[p] = std::max(m->geom_gap[g1], m->geom_gap[g2]);
  mjtNum friction[3];
  mjtNum* solref = m->pair_solref + mjNREF * p;
  mjtNum* solimp = m->pair_solimp + mjNIMP * p;
  const int pr1 = m->geom_priority[g1], pr2 = m->geom_priority[g2];
  if (pr1 != pr2) {
    const int g = pr1 > pr2 ? g1 : g2;
    m->pair_dim[p] = m->geom_condim[g];
    mju_copy(solref, m->geom_solref + mjNREF * g, mjNREF);
    mju_copy(solimp, m->geom_solimp + mjNIMP * g, mjNIMP);
    mju_copy(friction, m->geom_friction + 3 * g, 3);
  } else {
    m->pair_dim[p] = std::max(m->geom_condim[g1], m->geom_condim[g2]);
    const mjtNum s1 = m->geom_solmix[g1], s2 = m->geom_solmix[g2];
    mjtNum mix = 0.5;
    if (s1 >= mjMINVAL && s2 >= mjMINVAL)
      mix = s1 / (s1 + s2);
    else if (s1 < mjMINVAL && s2 >= mjMINVAL)
      mix = 0;
    else if (s1 >= mjMINVAL && s2 < mjMINVAL)
      mix = 1;
    const mjtNum* r1 = m->geom_solref + mjNREF * g1;
    const mjtNum* r2 = m->geom_solref + mjNREF * g2;
    for (int i = 0; i < mjNREF; ++i)
      solref[i] = r1[0] > 0 && r2[0] > 0 ? mix * r1[i] + (1 - mix) * r2[i] : std::min(r1[i], r2[i]);
    for (int i = 0; i < mjNIMP; ++i)
      solimp[i] =
          mix * m->geom_solimp[mjNIMP * g1 + i] + (1 - mix) * m->geom_solimp[mjNIMP * g2 + i];
    for (int i = 0; i < 3; ++i)
      friction[i] = std::max(m->geom_friction[3 * g1 + i], m->geom_friction[3 * g2 + i]);
  }
  mjtNum* f = m->pair_friction + 5 * p;
  f[0] = f[1] = friction[0];
  f[2] = friction[1];
  f[3] = f[4] = friction[2];
}

// Every per-pair array of one pair slot, to reorder the slots.
struct PairSlot {
  int dim, geom1, geom2, signature, name;
  mjtNum solref[mjNREF], solimp[mjNIMP], margin, gap, friction[5];
};

PairSlot ReadSlot(const mjModel* m, int p) {
  PairSlot s;
  s.dim = m->pair_dim[p];
  s.geom1 = m->pair_geom1[p];
  s.geom2 = m->pair_geom2[p];
  s.signature = m->pair_signature[p];
  s.name = m->name_pairadr[p];
  mju_copy(s.solref, m->pair_solref + mjNREF * p, mjNREF);
  mju_copy(s.solimp, m->pair_solimp + mjNIMP * p, mjNIMP);
  s.margin = m->pair_margin[p];
  s.gap = m->pair_gap[p];
  mju_copy(s.friction, m->pair_friction + 5 * p, 5);
  return s;
}

void WriteSlot(mjModel* m, int p, const PairSlot& s) {
  m->pair_dim[p] = s.dim;
  m->pair_geom1[p] = s.geom1;
  m->pair_geom2[p] = s.geom2;
  m->pair_signature[p] = s.signature;
  m->name_pairadr[p] = s.name;
  mju_copy(m->pair_solref + mjNREF * p, s.solref, mjNREF);
  mju_copy(m->pair_solimp + mjNIMP * p, s.solimp, mjNIMP);
  m->pair_margin[p] = s.margin;
  m->pair_gap[p] = s.gap;
  mju_copy(m->pair_friction + 5 * p, s.friction, 5);
}

}  // namespace

std::vector<GeomPair> SelectContactPairs(const mjModel* m,
                                         const std::vector<ContactPairConfig>& declared,
                                         const std::string& what, const std::string& field) {
  std::set<std::pair<int, int>> chosen;  // geom in the lower body, geom in the higher one
  for (size_t i = 0; i < declared.size(); ++i) {
    const std::string where = field + "[" + std::to_string(i) + "]";
    std::vector<int> a, b;
    for (const std::string& s : declared[i].a)
      for (int g : Select(m, s, what, "field '" + where + ".a'")) a.push_back(g);
    for (const std::string& s : declared[i].b)
      for (int g : Select(m, s, what, "field '" + where + ".b'")) b.push_back(g);
    size_t found = 0;
    for (int ga : a)
      for (int gb : b) {
        if (m->geom_bodyid[ga] == m->geom_bodyid[gb]) continue;
        const bool covered = CoveredByOwnPair(m, ga, gb);
        if (!covered && !DynamicallyCollides(m, ga, gb)) continue;
        ++found;
        if (covered) continue;
        const bool a_low = m->geom_bodyid[ga] < m->geom_bodyid[gb];
        chosen.insert(a_low ? std::make_pair(ga, gb) : std::make_pair(gb, ga));
      }
    if (!found)
      throw ConfigError("field '" + where + "': " + what +
                        " model lets none of these geoms collide (contype/conaffinity, welded or "
                        "parent bodies, or excluded)");
  }
  std::vector<GeomPair> out;
  for (const auto& [g1, g2] : chosen) out.push_back({g1, g2});
  // MuJoCo's dynamic order: by body pair, then geom ids.
  std::stable_sort(out.begin(), out.end(), [&](const GeomPair& x, const GeomPair& y) {
    return Signature(m, x.geom1, x.geom2) < Signature(m, y.geom1, y.geom2);
  });
  return out;
}

ModelPtr LoadSceneWithContacts(const std::string& path, const std::string& what,
                               const SceneConfig& scene,
                               const std::vector<ContactPairConfig>& declared,
                               const std::string& extra_xml) {
  ModelPtr plain = LoadScene(path, what, scene, extra_xml);
  if (declared.empty()) return plain;
  const std::vector<GeomPair> pairs =
      SelectContactPairs(plain.get(), declared, what, "model.planner_contacts");

  // The same MJCF with one placeholder <pair> per declared pair (any two named geoms; each is
  // rewritten below), compiled from a virtual file beside it so that its includes still resolve.
  std::vector<std::string> named;
  for (int g = 0; g < plain->ngeom && named.size() < 2; ++g) {
    const char* name = mj_id2name(plain.get(), mjOBJ_GEOM, g);
    if (name && *name) named.push_back(name);
  }
  if (named.size() < 2)
    throw ConfigError("field 'model.planner_contacts': " + what + " model '" + path +
                      "' needs at least two named geoms");
  std::ostringstream xml;
  xml << extra_xml << "  <contact>\n";
  for (size_t i = 0; i < pairs.size(); ++i)
    xml << "    <pair name=\"" << kDeclaredPrefix << i << "\" geom1=\"" << named[0] << "\" geom2=\""
        << named[1] << "\"/>\n";
  xml << "  </contact>\n";
  ModelPtr m = LoadModel(path, what + " (with planner_contacts)", xml.str());
  if (m->ngeom != plain->ngeom || m->nbody != plain->nbody ||
      m->npair != plain->npair + static_cast<int>(pairs.size()))
    throw ConfigError(what + " model '" + path + "': the contact wrapper changed the model");
  ApplyScene(m.get(), scene);

  // Slots in MuJoCo's merged order: by body pair, the model's own pairs before declared ones.
  std::vector<PairSlot> own, placeholder;
  for (int p = 0; p < m->npair; ++p)
    (IsDeclared(m.get(), p) ? placeholder : own).push_back(ReadSlot(m.get(), p));
  std::vector<std::pair<PairSlot, bool>> slots;  // slot and whether it is declared
  for (const PairSlot& s : own) slots.push_back({s, false});
  for (size_t i = 0; i < pairs.size(); ++i) {
    PairSlot s = placeholder[i];
    s.geom1 = pairs[i].geom1;
    s.geom2 = pairs[i].geom2;
    slots.push_back({s, true});
  }
  for (auto& [s, declared_pair] : slots) s.signature = Signature(m.get(), s.geom1, s.geom2);
  std::stable_sort(slots.begin(), slots.end(), [](const auto& x, const auto& y) {
    if (x.first.signature != y.first.signature) return x.first.signature < y.first.signature;
    return !x.second && y.second;
  });
  for (size_t p = 0; p < slots.size(); ++p) WriteSlot(m.get(), static_cast<int>(p), slots[p].first);
  RefreshDeclaredPairs(m.get());
  m->opt.collision = mjCOL_PAIR;
  return m;
}

void RefreshDeclaredPairs(mjModel* m) {
  for (int p = 0; p < m->npair; ++p)
    if (IsDeclared(m, p)) CombineParameters(m, p);
}

}  // namespace wbmppi
