#include "wbmppi/plant/scene.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "wbmppi/config/config_error.h"
#include "wbmppi/planner/noise.h"
#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {

namespace {

// Horizontal reach [m] of the robot (the subtree of the first free body other than the box) from
// its root in the model's default pose: the farthest geom's bounding sphere.
double RobotFootprint(const mjModel* m, int box_body) {
  int root = -1;
  for (int j = 0; j < m->njnt && root < 0; ++j)
    if (m->jnt_type[j] == mjJNT_FREE && m->jnt_bodyid[j] != box_body) root = m->jnt_bodyid[j];
  if (root < 0) return 0;
  DataPtr d(mj_makeData(m));
  mj_kinematics(m, d.get());
  const double* r = d->xpos + 3 * root;
  double reach = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    int b = m->geom_bodyid[g];
    while (b > 0 && b != root) b = m->body_parentid[b];
    if (b != root) continue;
    const double* p = d->geom_xpos + 3 * g;
    reach = std::max(reach, std::hypot(p[0] - r[0], p[1] - r[1]) + m->geom_rbound[g]);
  }
  return reach;
}

// Mean distance [m] of the points of an a x b rectangle from its centre: the lever arm of a
// uniformly loaded base's friction against turning about its centre. Midpoint rule on a 200 x 200
// grid: 0.38259 a for a square (closed form 0.382598 a).
double MeanLeverArm(double a, double b) {
  const int n = 200;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      sum += std::hypot(a * ((i + 0.5) / n - 0.5), b * ((j + 0.5) / n - 0.5));
  return sum / (n * n);
}

void ApplyBox(mjModel* m, int body, BoxKind kind, const BoxConfig& c) {
  const bool free_body = kind == BoxKind::kFree;
  const int geom = mj_name2id(m, mjOBJ_GEOM, kSceneBoxName);
  if (geom < 0 || m->geom_type[geom] != mjGEOM_BOX)
    throw ConfigError("scene: body 'box' needs a box geom named 'box'");
  const double half[3] = {c.size[0] / 2, c.size[1] / 2, c.size[2] / 2};
  // The box must leave room for the robot, which starts at the origin.
  const double reach = std::hypot(half[0], half[1]) + RobotFootprint(m, body);
  if (std::hypot(c.position[0], c.position[1]) < reach)
    throw ConfigError("field 'scene.box.position' = [" + std::to_string(c.position[0]) + ", " +
                      std::to_string(c.position[1]) +
                      "]: the box overlaps the robot's start pose; " +
                      "its centre must be at least " + std::to_string(reach) +
                      " m from the origin for this size");
  for (int i = 0; i < 3; ++i) m->geom_size[3 * geom + i] = half[i];
  m->geom_rbound[geom] = std::sqrt(half[0] * half[0] + half[1] * half[1] + half[2] * half[2]);
  m->geom_friction[3 * geom] = c.robot_friction;
  const int pair = mj_name2id(m, mjOBJ_PAIR, kSceneBoxFloorPair);
  if (pair >= 0) {
    m->pair_friction[5 * pair] = c.friction;  // both tangential directions
    m->pair_friction[5 * pair + 1] = c.friction;
  } else if (free_body) {
    throw ConfigError(std::string("scene: a free box needs a contact pair '") + kSceneBoxFloorPair +
                      "' (geoms box and floor) and the floor excluded from its other contacts, so "
                      "that field 'scene.box.friction' sets their friction");
  }
  const double pos[3] = {c.position[0], c.position[1], half[2]};
  const double quat[4] = {std::cos(c.yaw / 2), 0, 0, std::sin(c.yaw / 2)};
  if (kind == BoxKind::kStatic) {
    mju_copy3(m->body_pos + 3 * body, pos);
    mju_copy4(m->body_quat + 4 * body, quat);
    return;
  }
  const double a = c.size[0], b = c.size[1], h = c.size[2];
  m->body_mass[body] = c.mass;
  m->body_inertia[3 * body + 0] = c.mass / 12 * (b * b + h * h);
  m->body_inertia[3 * body + 1] = c.mass / 12 * (a * a + h * h);
  m->body_inertia[3 * body + 2] = c.mass / 12 * (a * a + b * b);
  if (kind == BoxKind::kPlanar) {
    // Resting at its height with its joints' reference (qpos0, MuJoCo's ref) at the world's
    // origin, so that the slides' qpos are world x and y and the hinge's the yaw; the keyframes
    // carry the start pose (qpos0 stays the reference: moving it would move the box's origin).
    const double origin[3] = {0, 0, half[2]};
    mju_copy3(m->body_pos + 3 * body, origin);
    const double upright[4] = {1, 0, 0, 0};
    mju_copy4(m->body_quat + 4 * body, upright);
    const double weight = c.mass * mju_norm3(m->opt.gravity);
    const double arm = MeanLeverArm(a, b);
    for (int j = m->body_jntadr[body]; j < m->body_jntadr[body] + m->body_jntnum[body]; ++j) {
      const bool hinge = m->jnt_type[j] == mjJNT_HINGE;
      const double* axis = m->jnt_axis + 3 * j;
      const double q = hinge ? axis[2] * c.yaw : axis[0] * pos[0] + axis[1] * pos[1];
      if (m->qpos0[m->jnt_qposadr[j]] != 0)
        throw ConfigError("scene: the planar box's joint " + std::to_string(j) +
                          " needs its reference at 0 (no 'ref' attribute in the MJCF)");
      for (int k = 0; k < m->nkey; ++k) m->key_qpos[k * m->nq + m->jnt_qposadr[j]] = q;
      // The floor contact as dry friction: Coulomb's limit for sliding, and for turning the same
      // force at the base's mean lever arm (uniform pressure).
      m->dof_frictionloss[m->jnt_dofadr[j]] = c.friction * weight * (hinge ? arm : 1.0);
    }
    return;
  }
  const int adr = m->jnt_qposadr[m->body_jntadr[body]];
  for (double* q : {m->qpos0 + adr}) {
    mju_copy3(q, pos);
    mju_copy4(q + 3, quat);
  }
  for (int k = 0; k < m->nkey; ++k) {
    mju_copy3(m->key_qpos + k * m->nq + adr, pos);
    mju_copy4(m->key_qpos + k * m->nq + adr + 3, quat);
  }
}

// Smooth value noise: bilinear interpolation of a seeded lattice with spacing `cell`,
// smoothstepped.
double Lattice(std::uint64_t seed, long i, long j) {
  NoiseStream s(seed, static_cast<std::uint64_t>(i) * 2654435761u, static_cast<std::uint64_t>(j));
  return s.Uniform();
}

double ValueNoise(std::uint64_t seed, double x, double y, double cell) {
  const double gx = x / cell, gy = y / cell;
  const long i = static_cast<long>(std::floor(gx)), j = static_cast<long>(std::floor(gy));
  auto smooth = [](double t) { return t * t * (3 - 2 * t); };
  const double fx = smooth(gx - i), fy = smooth(gy - j);
  const double a = Lattice(seed, i, j), b = Lattice(seed, i + 1, j);
  const double c = Lattice(seed, i, j + 1), d = Lattice(seed, i + 1, j + 1);
  return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
}

void ApplyTerrain(mjModel* m, int hf, const TerrainConfig& c) {
  const int nrow = m->hfield_nrow[hf], ncol = m->hfield_ncol[hf];
  float* data = m->hfield_data + m->hfield_adr[hf];
  double* size = m->hfield_size + 4 * hf;
  // The hfield geom's centre in the world gives the grid's world coordinates.
  int geom = -1;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_type[g] == mjGEOM_HFIELD && m->geom_dataid[g] == hf) geom = g;
  if (geom < 0) throw ConfigError("scene: hfield 'terrain' has no geom");
  const double cx = m->geom_pos[3 * geom], cy = m->geom_pos[3 * geom + 1];
  size[2] = std::max(c.roughness, 1e-4);
  for (int r = 0; r < nrow; ++r)
    for (int col = 0; col < ncol; ++col) {
      const double x = cx - size[0] + 2 * size[0] * col / (ncol - 1);
      const double y = cy - size[1] + 2 * size[1] * r / (nrow - 1);
      double h = ValueNoise(c.seed, x, y, c.bump_size);
      // Fade the bumps in from the level start pad over one bump size.
      const double fade = std::clamp((std::hypot(x, y) - c.flat_radius) / c.bump_size, 0.0, 1.0);
      data[r * ncol + col] = static_cast<float>(c.roughness > 0 ? h * fade : 0.0);
    }
}

void ApplyStairs(mjModel* m, int steps, const StairsConfig& c) {
  const double end = c.start_x + steps * c.run + c.landing;
  for (int i = 0; i < steps; ++i) {
    const int g = mj_name2id(m, mjOBJ_GEOM, ("step" + std::to_string(i)).c_str());
    const double x0 = c.start_x + i * c.run;
    const double top = std::max(StepTop(c, i), 1e-3);
    const double half[3] = {(end - x0) / 2, c.width / 2, top / 2};
    for (int k = 0; k < 3; ++k) m->geom_size[3 * g + k] = half[k];
    m->geom_rbound[g] = std::sqrt(half[0] * half[0] + half[1] * half[1] + half[2] * half[2]);
    m->geom_pos[3 * g] = (x0 + end) / 2;
    m->geom_pos[3 * g + 1] = 0;
    m->geom_pos[3 * g + 2] = top / 2;
  }
}

void ApplyObject(mjModel* m, const SceneObjectConfig& c, std::size_t index) {
  const std::string field = "field 'scene.objects[" + std::to_string(index) + "].";
  const int body = mj_name2id(m, mjOBJ_BODY, c.name.c_str());
  if (body < 0)
    throw ConfigError(field + "name': the model has no body '" + c.name +
                      "' (bodies: " + ModelNames(m, mjOBJ_BODY, m->nbody) + ")");
  if (m->body_jntnum[body] != 1 || m->jnt_type[m->body_jntadr[body]] != mjJNT_FREE ||
      m->body_geomnum[body] < 1)
    throw ConfigError(field + "name': body '" + c.name +
                      "' is not a free body with a geom (one free joint)");
  const int geom = m->body_geomadr[body];
  const bool sphere = m->geom_type[geom] == mjGEOM_SPHERE;
  if (!sphere && m->geom_type[geom] != mjGEOM_BOX)
    throw ConfigError(field + "name': the first geom of body '" + c.name +
                      "' is neither a sphere nor a box");
  double* size = m->geom_size + 3 * geom;
  if (!c.size.empty()) {
    if (c.size.size() != (sphere ? 1u : 3u))
      throw ConfigError(field + "size': has " + std::to_string(c.size.size()) +
                        " entries; allowed " + (sphere ? "1 (the sphere's diameter)" : "3") +
                        " for body '" + c.name + "'");
    for (std::size_t i = 0; i < c.size.size(); ++i) size[i] = c.size[i] / 2;
    m->geom_rbound[geom] = sphere ? size[0] : mju_norm3(size);
  }
  const double half_height = sphere ? size[0] : size[2];
  const double reach = (sphere ? size[0] : std::hypot(size[0], size[1])) + RobotFootprint(m, body);
  if (std::hypot(c.position[0], c.position[1]) < reach)
    throw ConfigError(field +
                      "position': the object overlaps the robot's start pose; its centre "
                      "must be at least " +
                      std::to_string(reach) + " m from the origin");
  if (c.mass > 0 || !c.size.empty()) {
    if (c.mass > 0) m->body_mass[body] = c.mass;
    const double mass = m->body_mass[body];
    for (int i = 0; i < 3; ++i) {
      const double a = 2 * size[(i + 1) % 3], b = 2 * size[(i + 2) % 3];
      m->body_inertia[3 * body + i] =
          sphere ? 0.4 * mass * size[0] * size[0] : mass / 12 * (a * a + b * b);
    }
  }
  if (c.friction >= 0) m->geom_friction[3 * geom] = c.friction;
  if (c.rolling_friction >= 0) m->geom_friction[3 * geom + 2] = c.rolling_friction;
  const double pos[3] = {c.position[0], c.position[1], half_height};
  const double quat[4] = {std::cos(c.yaw / 2), 0, 0, std::sin(c.yaw / 2)};
  const int adr = m->jnt_qposadr[m->body_jntadr[body]];
  mju_copy3(m->qpos0 + adr, pos);
  mju_copy4(m->qpos0 + adr + 3, quat);
  for (int k = 0; k < m->nkey; ++k) {
    mju_copy3(m->key_qpos + k * m->nq + adr, pos);
    mju_copy4(m->key_qpos + k * m->nq + adr + 3, quat);
  }
}

}  // namespace

SceneContents FindSceneContents(const mjModel* m) {
  SceneContents s;
  s.box_body = mj_name2id(m, mjOBJ_BODY, kSceneBoxName);
  if (s.box_body >= 0) {
    const int j = m->body_jntadr[s.box_body];
    const int n = m->body_jntnum[s.box_body];
    s.box_kind = n == 0                         ? BoxKind::kStatic
                 : m->jnt_type[j] == mjJNT_FREE ? BoxKind::kFree
                                                : BoxKind::kPlanar;
    if (s.box_kind == BoxKind::kPlanar) {
      // Slides along x and y, then at most one hinge about z (state_map.h's planar body).
      for (int k = j; k < j + n; ++k) {
        const double* a = m->jnt_axis + 3 * k;
        const bool slide_xy = m->jnt_type[k] == mjJNT_SLIDE && std::abs(a[2]) < 1e-9;
        const bool yaw = m->jnt_type[k] == mjJNT_HINGE && k == j + n - 1 &&
                         std::abs(a[0]) + std::abs(a[1]) < 1e-9;
        if (!slide_xy && !yaw)
          throw ConfigError(
              "scene: body 'box' has joints that are neither one free joint nor "
              "slides along the floor followed by at most one vertical hinge");
      }
    }
  }
  s.terrain = mj_name2id(m, mjOBJ_HFIELD, "terrain");
  while (mj_name2id(m, mjOBJ_GEOM, ("step" + std::to_string(s.steps)).c_str()) >= 0) ++s.steps;
  return s;
}

ModelPtr LoadScene(const std::string& path, const std::string& what, const SceneConfig& scene,
                   const std::string& extra_xml) {
  ModelPtr m = LoadModel(path, what, extra_xml);
  ApplyScene(m.get(), scene);
  return m;
}

void ApplyScene(mjModel* m, const SceneConfig& scene) {
  const SceneContents s = FindSceneContents(m);
  if (s.box_body >= 0) ApplyBox(m, s.box_body, s.box_kind, scene.box);
  if (s.terrain >= 0) ApplyTerrain(m, s.terrain, scene.terrain);
  if (s.steps > 0) ApplyStairs(m, s.steps, scene.stairs);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) ApplyObject(m, scene.objects[i], i);
  DataPtr d(mj_makeData(m));
  mj_setConst(m, d.get());
}

}  // namespace wbmppi
