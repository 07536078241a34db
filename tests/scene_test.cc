#include "wbmppi/plant/scene.h"

#include <gtest/gtest.h>

#include <cmath>

#include "wbmppi/config/config_error.h"

namespace wbmppi {
namespace {

ModelPtr Load(const std::string& scene) {
  return LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/" + scene + "_planner.xml", scene);
}

// A box of this size, 2 kg, at (1.2, -0.5) turned by 0.3 rad: not the shipped layout.
SceneConfig MovedBox(double a, double b, double c) {
  SceneConfig s;
  s.box.size = {a, b, c};
  s.box.mass = 2.0;
  s.box.position = {1.2, -0.5};
  s.box.yaw = 0.3;
  return s;
}

TEST(SceneTest, FreeBoxTakesSizeMassInertiaAndPose) {
  ModelPtr m = Load("box_push");
  SceneConfig s = MovedBox(0.4, 0.3, 0.2);
  s.box.robot_friction = 0.05;
  ApplyScene(m.get(), s);
  const int body = mj_name2id(m.get(), mjOBJ_BODY, "box");
  const int geom = mj_name2id(m.get(), mjOBJ_GEOM, "box");
  EXPECT_DOUBLE_EQ(m->geom_size[3 * geom + 0], 0.2);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * geom + 2], 0.1);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * geom], 0.05);
  EXPECT_DOUBLE_EQ(m->body_mass[body], 2.0);
  EXPECT_NEAR(m->body_inertia[3 * body + 2], 2.0 / 12 * (0.16 + 0.09),
              1e-12);  // m (a^2 + b^2) / 12
  const int adr = m->jnt_qposadr[m->body_jntadr[body]];
  const double* key = m->key_qpos + adr;  // keyframe 0 = home
  EXPECT_DOUBLE_EQ(key[0], 1.2);
  EXPECT_DOUBLE_EQ(key[1], -0.5);
  EXPECT_DOUBLE_EQ(key[2], 0.1);  // resting on the floor
  EXPECT_NEAR(2 * std::atan2(key[6], key[3]), 0.3, 1e-12);
  // The box settles on the floor without moving: it is where the config says.
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  for (int i = 0; i < 50; ++i) mj_step(m.get(), d.get());
  EXPECT_NEAR(d->qpos[adr + 2], 0.1, 0.005);
  EXPECT_NEAR(d->qpos[adr + 0], 1.2, 0.005);
}

// How far the box slides [m] in 1.5 s after being launched along +x at 1 m/s, away from the robot,
// on the plant model (elliptic cone) with the given scene.box.friction.
double SlideDistance(double friction) {
  ModelPtr m =
      LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/box_push_plant.xml", "box_push");
  SceneConfig s;
  s.box.friction = friction;
  ApplyScene(m.get(), s);
  const int body = mj_name2id(m.get(), mjOBJ_BODY, "box");
  const int qadr = m->jnt_qposadr[m->body_jntadr[body]];
  const int vadr = m->jnt_dofadr[m->body_jntadr[body]];
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  for (int i = 0; i < 100; ++i) mj_step(m.get(), d.get());  // settle on the floor
  const double x0 = d->qpos[qadr];
  d->qvel[vadr] = 1.0;
  for (int i = 0; i < 750; ++i) mj_step(m.get(), d.get());
  return d->qpos[qadr] - x0;
}

TEST(SceneTest, BoxFrictionIsTheBoxFloorFrictionExactly) {
  // Coulomb sliding from v0 stops after v0^2 / (2 mu g). Before, MuJoCo's rule (the larger of the
  // two geoms' coefficients) made every value below the floor's 0.8 give 0.8: 0.05 and 0.4 slid the
  // same. MuJoCo's soft contact lets the box creep a little: 10 % tolerance.
  const double g = 9.81;
  for (double mu : {0.15, 0.3, 0.6}) {
    const double expected = 1.0 / (2 * mu * g);
    EXPECT_NEAR(SlideDistance(mu), expected, 0.1 * expected) << "friction " << mu;
  }
  // At 0.05 the box is still sliding after 1.5 s: x = v0 t - mu g t^2 / 2 = 0.945 m.
  const double x = 1.5 - 0.05 * g * 1.5 * 1.5 / 2;
  EXPECT_NEAR(SlideDistance(0.05), x, 0.1 * x);
}

TEST(SceneTest, PlanarBoxTakesPoseMassAndItsFloorFrictionOnItsJoints) {
  ModelPtr m = Load("box_push_planar");
  SceneConfig s = MovedBox(0.4, 0.4, 0.2);
  s.box.friction = 0.6;
  ApplyScene(m.get(), s);
  EXPECT_EQ(FindSceneContents(m.get()).box_kind, BoxKind::kPlanar);
  const int body = mj_name2id(m.get(), mjOBJ_BODY, "box");
  EXPECT_DOUBLE_EQ(m->body_mass[body], 2.0);
  EXPECT_DOUBLE_EQ(m->body_pos[3 * body + 2], 0.1);  // resting at its height
  const int j = m->body_jntadr[body];
  ASSERT_EQ(m->body_jntnum[body], 3);
  const int adr = m->jnt_qposadr[j];
  // Joints referenced at the world's origin (qpos = world x, y, yaw); the keyframe has the pose.
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m->qpos0[adr + k], 0.0);
  EXPECT_DOUBLE_EQ(m->key_qpos[adr + 0], 1.2);
  EXPECT_DOUBLE_EQ(m->key_qpos[adr + 1], -0.5);
  EXPECT_DOUBLE_EQ(m->key_qpos[adr + 2], 0.3);
  // Coulomb's limit mu m g on each slide; on the hinge the same force at the mean distance of a
  // square's points from its centre, a (sqrt 2 + ln(1 + sqrt 2)) / 6 = 0.3826 a.
  const double weight = 0.6 * 2.0 * 9.81;
  const double arm = 0.4 * (std::sqrt(2.0) + std::log(1 + std::sqrt(2.0))) / 6;
  const int dof = m->jnt_dofadr[j];
  EXPECT_NEAR(m->dof_frictionloss[dof + 0], weight, 1e-12);
  EXPECT_NEAR(m->dof_frictionloss[dof + 1], weight, 1e-12);
  EXPECT_NEAR(m->dof_frictionloss[dof + 2], weight * arm, 1e-5 * weight * arm);
  // The planner's frictionloss: false removes the robot's joint friction, not the box's.
  SolverConfig trade;
  trade.frictionloss = false;
  ApplySolver(m.get(), trade);
  EXPECT_NEAR(m->dof_frictionloss[dof], weight, 1e-12);
  EXPECT_EQ(m->dof_frictionloss[6], 0.0);  // the robot's first leg joint
}

// The planar box launched at v0 = 1 m/s along x, or spun at w0 = 6 rad/s about z, comes to rest as
// Coulomb friction says: after v0^2 / (2 mu g), or w0^2 / (2 alpha) with alpha = mu m g r / I_zz
// (0.34 s and 0.16 s: 34 and 16 of the planner model's 10 ms steps).
TEST(SceneTest, PlanarBoxSlidesAndTurnsToRestAsCoulombFrictionSays) {
  ModelPtr m = Load("box_push_planar");
  SceneConfig s;
  s.box.friction = 0.3;
  ApplyScene(m.get(), s);
  const int body = mj_name2id(m.get(), mjOBJ_BODY, "box");
  const int adr = m->jnt_qposadr[m->body_jntadr[body]];
  const int dof = m->jnt_dofadr[m->body_jntadr[body]];
  const double g = 9.81, a = 0.36;
  const double r = a * (std::sqrt(2.0) + std::log(1 + std::sqrt(2.0))) / 6;
  const double alpha = 0.3 * 3.5 * g * r / (3.5 * (a * a + a * a) / 12);
  for (int axis : {0, 2}) {
    DataPtr d(mj_makeData(m.get()));
    mj_resetDataKeyframe(m.get(), d.get(), 0);
    const double speed = axis == 0 ? 1.0 : 6.0;
    d->qvel[dof + axis] = speed;
    const double start = d->qpos[adr + axis];
    for (int i = 0; i < 150; ++i) mj_step(m.get(), d.get());  // 1.5 s, longer than either stop
    const double expected = speed * speed / (2 * (axis == 0 ? 0.3 * g : alpha));
    // MuJoCo's soft dry friction lets it creep a little after it stops: 10 % as for the free box.
    EXPECT_NEAR(d->qpos[adr + axis] - start, expected, 0.1 * expected) << "axis " << axis;
    EXPECT_LT(std::abs(d->qvel[dof + axis]), 0.02) << "axis " << axis;
  }
}

TEST(SceneTest, StaticBoxRestsOnTheFloor) {
  ModelPtr m = Load("box_climb");
  SceneConfig s;
  s.box.size = {1.0, 0.8, 0.20};
  s.box.position = {1.3, 0.2};
  ApplyScene(m.get(), s);
  const int body = mj_name2id(m.get(), mjOBJ_BODY, "box");
  EXPECT_DOUBLE_EQ(m->body_pos[3 * body + 2], 0.10);
  EXPECT_DOUBLE_EQ(m->body_pos[3 * body + 0], 1.3);
}

TEST(SceneTest, BoxOverlappingTheRobotIsRejected) {
  ModelPtr m = Load("box_push");
  SceneConfig s;
  s.box.position = {0.3, 0.0};
  try {
    ApplyScene(m.get(), s);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.box.position"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("overlaps"), std::string::npos);
  }
}

TEST(SceneTest, TerrainIsSeededBoundedAndLevelAtTheStart) {
  ModelPtr a = Load("rough"), b = Load("rough"), c = Load("rough");
  SceneConfig s;
  s.terrain.roughness = 0.08;
  ApplyScene(a.get(), s);
  ApplyScene(b.get(), s);
  s.terrain.seed = 2;
  ApplyScene(c.get(), s);
  const int n = a->nhfielddata;
  int differ = 0;
  float hi = 0;
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(a->hfield_data[i], b->hfield_data[i]);
    differ += a->hfield_data[i] != c->hfield_data[i];
    hi = std::max(hi, a->hfield_data[i]);
  }
  EXPECT_GT(differ, n / 2);
  EXPECT_LE(hi, 1.0f);
  EXPECT_DOUBLE_EQ(a->hfield_size[2], 0.08);  // elevation scale = roughness
  // A ray straight down at the start pad hits height 0; somewhere ahead it hits a bump.
  DataPtr d(mj_makeData(a.get()));
  mj_forward(a.get(), d.get());
  const mjtByte world[mjNGROUP] = {1, 0, 0, 0, 0, 0};
  const double down[3] = {0, 0, -1};
  int geom = -1;
  const double start[3] = {0.1, 0.1, 1.0};
  EXPECT_NEAR(1.0 - mj_ray(a.get(), d.get(), start, down, world, 1, -1, &geom), 0.0, 1e-3);
  double max_height = 0;
  for (double x = 1.0; x < 3.0; x += 0.05) {
    const double p[3] = {x, 0.0, 1.0};
    max_height = std::max(max_height, 1.0 - mj_ray(a.get(), d.get(), p, down, world, 1, -1, &geom));
  }
  EXPECT_GT(max_height, 0.02);
  EXPECT_LE(max_height, 0.08 + 1e-6);
}

TEST(SceneTest, StairsHaveTheConfiguredRiseAndRun) {
  ModelPtr m = Load("stairs");
  SceneConfig s;
  s.stairs.rise = 0.12;
  s.stairs.run = 0.25;
  s.stairs.start_x = 1.0;
  ApplyScene(m.get(), s);
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  const mjtByte world[mjNGROUP] = {1, 0, 0, 0, 0, 0};
  const double down[3] = {0, 0, -1};
  int geom = -1;
  for (int i = 0; i < FindSceneContents(m.get()).steps; ++i) {
    const double p[3] = {1.0 + (i + 0.5) * 0.25, 0.0, 2.0};
    EXPECT_NEAR(2.0 - mj_ray(m.get(), d.get(), p, down, world, 1, -1, &geom), 0.12 * (i + 1), 1e-9);
  }
}

}  // namespace
}  // namespace wbmppi

namespace wbmppi {
namespace {

TEST(SceneObjectTest, ANamedBallTakesSizeMassFrictionAndPoseAndRestsOnTheFloor) {
  ModelPtr m = Load("ball");
  SceneConfig s;
  SceneObjectConfig ball;
  ball.name = "ball";
  ball.position = {0.9, 0.4};
  ball.size = {0.3};  // diameter
  ball.mass = 1.5;
  ball.friction = 0.7;
  ball.rolling_friction = 0.01;
  s.objects = {ball};
  ApplyScene(m.get(), s);
  const int body = mj_name2id(m.get(), mjOBJ_BODY, "ball");
  const int geom = m->body_geomadr[body];
  EXPECT_DOUBLE_EQ(m->geom_size[3 * geom], 0.15);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * geom], 0.7);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * geom + 2], 0.01);
  EXPECT_DOUBLE_EQ(m->body_mass[body], 1.5);
  for (int i = 0; i < 3; ++i)  // a solid sphere: 2/5 m r^2
    EXPECT_NEAR(m->body_inertia[3 * body + i], 0.4 * 1.5 * 0.15 * 0.15, 1e-12);
  const int adr = m->jnt_qposadr[m->body_jntadr[body]];
  EXPECT_DOUBLE_EQ(m->key_qpos[adr + 0], 0.9);
  EXPECT_DOUBLE_EQ(m->key_qpos[adr + 1], 0.4);
  EXPECT_DOUBLE_EQ(m->key_qpos[adr + 2], 0.15);
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  for (int i = 0; i < 100; ++i) mj_step(m.get(), d.get());
  EXPECT_NEAR(d->qpos[adr + 2], 0.15, 0.005);  // resting: it neither sinks nor falls
  EXPECT_NEAR(d->qpos[adr + 0], 0.9, 0.005);
}

TEST(SceneObjectTest, ABoxObjectTakesItsExtentsAndUnsetFieldsKeepTheModels) {
  ModelPtr m = Load("box_push");
  const int body = mj_name2id(m.get(), mjOBJ_BODY, "box");
  const double mass = m->body_mass[body];
  SceneConfig s;
  s.box.position = {3.0, 0.0};  // the placeholder moved away; the object entry sets it after
  SceneObjectConfig box;
  box.name = "box";
  box.position = {1.5, -1.0};
  box.size = {0.2, 0.4, 0.1};
  s.objects = {box};
  ApplyScene(m.get(), s);
  const int geom = m->body_geomadr[body];
  EXPECT_DOUBLE_EQ(m->geom_size[3 * geom + 1], 0.2);
  EXPECT_DOUBLE_EQ(m->body_mass[body], mass);  // mass 0: the model's
  EXPECT_NEAR(m->body_inertia[3 * body + 2], mass / 12 * (0.04 + 0.16), 1e-12);
  const int adr = m->jnt_qposadr[m->body_jntadr[body]];
  EXPECT_DOUBLE_EQ(m->key_qpos[adr + 1], -1.0);
  EXPECT_DOUBLE_EQ(m->key_qpos[adr + 2], 0.05);
}

TEST(SceneObjectTest, AnObjectTheModelLacksOrCannotTakeIsAConfigErrorNamingTheField) {
  const auto error = [](const std::string& scene, SceneObjectConfig o) {
    ModelPtr m = Load(scene);
    SceneConfig s;
    s.objects = {SceneObjectConfig{}, o};
    s.objects[0].name = scene == "ball" ? "ball" : "box";
    s.objects[0].position = {1.5, 0.0};
    try {
      ApplyScene(m.get(), s);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SceneObjectConfig o;
  o.name = "cube";
  std::string e = error("ball", o);
  EXPECT_NE(e.find("scene.objects[1].name"), std::string::npos) << e;
  EXPECT_NE(e.find("ball"), std::string::npos) << e;  // what the model has
  o.position = {2.0, 0.0};
  o.name = "FR_thigh";  // a hinged body
  e = error("ball", o);
  EXPECT_NE(e.find("not a free body"), std::string::npos) << e;
  o.name = "ball";
  o.size = {0.2, 0.2, 0.2};  // a sphere takes one value
  e = error("ball", o);
  EXPECT_NE(e.find("scene.objects[1].size"), std::string::npos) << e;
  o.size = {};
  o.position = {0.2, 0.0};  // under the robot
  e = error("ball", o);
  EXPECT_NE(e.find("scene.objects[1].position"), std::string::npos) << e;
  EXPECT_NE(e.find("overlaps the robot"), std::string::npos) << e;
}

}  // namespace
}  // namespace wbmppi
