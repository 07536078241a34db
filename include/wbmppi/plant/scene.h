#pragma once
/// @file
/// Scene parameters applied to compiled models: box size, mass and pose, terrain roughness, stairs.
///
/// Scenes are MJCF files with named placeholders (a body "box" with geom "box", an hfield
/// "terrain", geoms "step0".."stepN"). The same SceneConfig is applied to the planner and the plant
/// model, so both see the same world; only what a scene contains is changed.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>
#include <vector>

#include "wbmppi/config/fields.h"
#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {

/// Name of the scene's box body and geom (the placeholder scene files use).
inline constexpr const char* kSceneBoxName = "box";
/// Name of the explicit contact pair box against floor that a free box's scene declares (with the
/// floor excluded from the box's other contacts), so that its friction is exactly the config's.
inline constexpr const char* kSceneBoxFloorPair = "box_floor";

/// A box: static (climb), free (push) or planar (a push planner model), named "box" in the MJCF.
struct BoxConfig {
  std::vector<double> size = {0.36, 0.36, 0.36};  ///< full extents x, y, z [m]
  std::vector<double> position = {1.0, 0.0};      ///< centre x, y [m]; it rests on the floor
  double yaw = 0.0;                               ///< [rad]
  double mass = 3.5;                              ///< free and planar boxes only [kg]
  /// Sliding friction of the box-floor contact, exactly (an explicit contact pair, so MuJoCo's
  /// rule of taking the larger of the two geoms' coefficients does not apply). Free boxes only; a
  /// planar box gets it as dry friction on its joints: friction x weight [N] on each slide, and
  /// that force at the base's mean lever arm [N m] on the hinge.
  double friction = 0.8;
  /// Sliding friction of the box geom itself, for its contacts with the robot (MuJoCo combines it
  /// with the robot geom's by taking the larger).
  double robot_friction = 0.1;
};

template <class V>
void Visit(V& v, BoxConfig& c) {
  v.Doubles("size", c.size, 3, 3, 0.02, 5.0);
  v.Doubles("position", c.position, 2, 2, -1e3, 1e3);
  v.Double("yaw", c.yaw, -10.0, 10.0);
  v.Double("mass", c.mass, 0.01, 1000.0);
  v.Double("friction", c.friction, 0.0, 5.0);
  v.Double("robot_friction", c.robot_friction, 0.0, 5.0);
}

/// Random smooth bumps on the hfield named "terrain".
struct TerrainConfig {
  double roughness = 0.05;    ///< peak-to-peak height of the bumps [m]
  double bump_size = 0.25;    ///< typical bump width [m]
  double flat_radius = 0.45;  ///< level ground around the start position (x = y = 0) [m]
  std::uint64_t seed = 1;     ///< terrain generator seed (independent of the planner seed)
};

template <class V>
void Visit(V& v, TerrainConfig& c) {
  v.Double("roughness", c.roughness, 0.0, 0.3);
  v.Double("bump_size", c.bump_size, 0.02, 5.0);
  v.Double("flat_radius", c.flat_radius, 0.0, 100.0);
  v.UInt64("seed", c.seed);
}

/// A straight staircase along +x made of the geoms "step0".."stepN-1", ending in a landing.
struct StairsConfig {
  double rise = 0.15;    ///< step height [m]
  double run = 0.20;     ///< step depth [m]
  double start_x = 0.8;  ///< front edge of the first step [m]
  double width = 1.2;    ///< [m]
  double landing = 1.0;  ///< depth of the top landing [m]
};

template <class V>
void Visit(V& v, StairsConfig& c) {
  v.Double("rise", c.rise, 0.0, 0.4);
  v.Double("run", c.run, 0.05, 2.0);
  v.Double("start_x", c.start_x, 0.3, 100.0);
  v.Double("width", c.width, 0.3, 20.0);
  v.Double("landing", c.landing, 0.3, 100.0);
}

/// A named free object of the scene (a ball, a block): the free body `name`, whose first geom is a
/// sphere or a box, gets this start pose and whichever of size, mass and friction are given (the
/// model's own otherwise). It starts resting on the floor (z = 0). Given a size or a mass, its
/// inertia becomes a solid one's.
struct SceneObjectConfig {
  std::string name;                           ///< the MJCF body (with a free joint)
  std::vector<double> position = {1.0, 0.0};  ///< centre x, y [m]
  double yaw = 0.0;                           ///< [rad]
  std::vector<double> size;  ///< sphere: [diameter]; box: [x, y, z] full extents [m]; [] = model's
  double mass = 0.0;         ///< [kg]; 0 = the model's
  double friction = -1.0;    ///< the geom's sliding friction; < 0 = the model's
  double rolling_friction = -1.0;  ///< the geom's rolling friction [m]; < 0 = the model's
};

template <class V>
void Visit(V& v, SceneObjectConfig& c) {
  v.String("name", c.name);
  if (c.name.empty()) v.Fail("name", "is required (the object's MJCF body)");
  v.Doubles("position", c.position, 2, 2, -1e3, 1e3);
  v.Double("yaw", c.yaw, -10.0, 10.0);
  v.Doubles("size", c.size, 0, 3, 0.005, 5.0);
  if (c.size.size() == 2) v.Fail("size", "has 2 entries; allowed 1 (a sphere's diameter) or 3");
  v.Double("mass", c.mass, 0.0, 1000.0);
  v.Double("friction", c.friction, -1.0, 5.0);
  v.Double("rolling_friction", c.rolling_friction, -1.0, 1.0);
}

struct SceneConfig {
  BoxConfig box;
  TerrainConfig terrain;
  StairsConfig stairs;
  std::vector<SceneObjectConfig> objects;  ///< named free objects besides the box
};

template <class V>
void Visit(V& v, SceneConfig& c) {
  v.Struct("box", c.box);
  v.Struct("terrain", c.terrain);
  v.Struct("stairs", c.stairs);
  v.List("objects", c.objects, 0);
}

/// How the box moves: welded to the world (climb), free (push), or planar (a reduced planner
/// model of a free box: slides along x and y and a hinge about z, its floor contact replaced by
/// the joints' dry friction; state_map.h maps the plant's free box onto it).
enum class BoxKind { kStatic, kFree, kPlanar };

/// What a model contains of the scene placeholders.
struct SceneContents {
  int box_body = -1;  ///< body "box", or -1
  BoxKind box_kind = BoxKind::kStatic;
  int terrain = -1;  ///< hfield "terrain", or -1
  int steps = 0;     ///< number of "stepI" geoms
};

SceneContents FindSceneContents(const mjModel* m);

/// Applies the scene to a compiled model (geometry, masses, inertias, keyframes) and recomputes its
/// derived constants. Throws ConfigError naming the field if the scene is inconsistent, e.g. a box
/// that overlaps the robot's start pose, or an object the model lacks.
void ApplyScene(mjModel* m, const SceneConfig& scene);

/// Loads an MJCF file (with `extra_xml` as LoadModel's) and applies the scene to it (LoadModel +
/// ApplyScene).
ModelPtr LoadScene(const std::string& path, const std::string& what, const SceneConfig& scene,
                   const std::string& extra_xml = "");

/// Height of the top of step i (0-based) [m].
inline double StepTop(const StairsConfig& s, int i) { return (i + 1) * s.rise; }

}  // namespace wbmppi
