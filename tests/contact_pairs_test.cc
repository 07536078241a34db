// model.planner_contacts: a declaration that covers every contact of a model simulates exactly what
// MuJoCo's dynamic collision would (the same trajectory, bit for bit, with the robot hitting the
// floor and a free box), a smaller one lets only its pairs collide, perturbed friction reaches the
// declared pairs, and bad names are rejected with what the model has.
#include "wbmppi/plant/contact_pairs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/plant/perturbation.h"
#include "wbmppi/plant/scene.h"

namespace wbmppi {
namespace {

const std::string kModels = std::string(WBMPPI_SOURCE_DIR) + "/models/go1/";
const std::string kConfigs = std::string(WBMPPI_SOURCE_DIR) + "/configs/";

std::string GeomName(const mjModel* m, int g) {
  const char* n = mj_id2name(m, mjOBJ_GEOM, g);
  return n ? n : "geom" + std::to_string(g);
}

// Steps both models from the home keyframe (shifted by `dx` toward +x) under the same controls:
// home plus large deterministic swings that make the robot stumble and fall. Expects identical
// states after every step; returns the geom pairs the first model touched.
std::set<std::pair<std::string, std::string>> ExpectSameSteps(const mjModel* a, const mjModel* b,
                                                              double dx, int steps) {
  DataPtr da(mj_makeData(a)), db(mj_makeData(b));
  mj_resetDataKeyframe(a, da.get(), 0);
  mj_resetDataKeyframe(b, db.get(), 0);
  da->qpos[0] += dx;
  db->qpos[0] += dx;
  std::set<std::pair<std::string, std::string>> touched;
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < a->nu; ++i) {
      const double u = a->key_ctrl[i] + 0.9 * std::sin(0.05 * k * (1 + i % 3) + i);
      da->ctrl[i] = db->ctrl[i] = u;
    }
    mj_step(a, da.get());
    mj_step(b, db.get());
    bool same = da->ncon == db->ncon;
    for (int i = 0; i < a->nq; ++i) same = same && da->qpos[i] == db->qpos[i];
    for (int i = 0; i < a->nv; ++i) same = same && da->qvel[i] == db->qvel[i];
    if (!same) {
      ADD_FAILURE() << "the states differ after step " << k << " (contacts " << da->ncon << " / "
                    << db->ncon << ")";
      return touched;
    }
    for (int c = 0; c < da->ncon; ++c)
      touched.insert({GeomName(a, da->contact[c].geom1), GeomName(a, da->contact[c].geom2)});
  }
  return touched;
}

TEST(ContactPairsTest, DeclaringEveryContactReproducesMujocosDynamicCollisionBitForBit) {
  // The push scene: robot geoms against the floor and a free box, the box against the floor
  // through the scene's own explicit pair (its other floor contacts excluded).
  const std::string path = kModels + "box_push_planner.xml";
  SceneConfig scene;
  scene.box.position = {0.6, 0.0};  // the robot starts 0.15 m closer: within its legs' reach
  ModelPtr plain = LoadScene(path, "planner", scene);
  ModelPtr pairs =
      LoadSceneWithContacts(path, "planner", scene, {{{"subtree:trunk"}, {"world", "box"}}});
  EXPECT_EQ(plain->opt.collision, mjCOL_ALL);
  EXPECT_EQ(pairs->opt.collision, mjCOL_PAIR);  // no broad phase
  EXPECT_GT(pairs->npair, plain->npair);
  const auto touched = ExpectSameSteps(plain.get(), pairs.get(), 0.15, 400);
  // The comparison covered more than feet on the floor.
  int robot_box = 0, non_foot = 0;
  bool box_floor = false;
  for (const auto& [g1, g2] : touched) {
    if ((g1 == "box" && g2 == "floor") || (g1 == "floor" && g2 == "box")) box_floor = true;
    if (g1 == "box" || g2 == "box") ++robot_box;
    if (g1.find("foot") == std::string::npos && g2.find("foot") == std::string::npos) ++non_foot;
  }
  EXPECT_TRUE(box_floor);
  EXPECT_GE(robot_box, 2);  // the box against the floor and against at least one robot geom
  EXPECT_GE(non_foot, 2);   // e.g. the root or a shin on the floor, the box on the floor
}

TEST(ContactPairsTest, OnlyTheDeclaredPairsCollide) {
  const std::string path = kModels + "flat_planner.xml";
  ModelPtr plain = LoadScene(path, "planner", SceneConfig{});
  ModelPtr feet = LoadSceneWithContacts(
      path, "planner", SceneConfig{}, {{{"FR_foot", "FL_foot", "RR_foot", "RL_foot"}, {"floor"}}});
  EXPECT_EQ(feet->npair, 4);
  // Unpowered, the robot collapses: in the full model the shins and root reach the floor; in
  // the declared one only feet touch it (and the rest sinks through).
  auto contacts = [](const mjModel* m, std::set<std::string>& names) {
    DataPtr d(mj_makeData(m));
    mj_resetDataKeyframe(m, d.get(), 0);
    for (int k = 0; k < 300; ++k) {
      mju_zero(d->ctrl, m->nu);
      mj_step(m, d.get());
      for (int c = 0; c < d->ncon; ++c) {
        names.insert(GeomName(m, d->contact[c].geom1));
        names.insert(GeomName(m, d->contact[c].geom2));
      }
    }
  };
  std::set<std::string> all, declared;
  contacts(plain.get(), all);
  contacts(feet.get(), declared);
  EXPECT_GT(all.size(), 5u);  // floor, four feet and more
  EXPECT_EQ(declared, (std::set<std::string>{"floor", "FR_foot", "FL_foot", "RR_foot", "RL_foot"}));
}

TEST(ContactPairsTest, DeclaredPairsFollowAPerturbedFloorFriction) {
  const std::string path = kModels + "flat_planner.xml";
  ModelPtr plain = LoadScene(path, "planner", SceneConfig{});
  ModelPtr pairs =
      LoadSceneWithContacts(path, "planner", SceneConfig{}, {{{"subtree:trunk"}, {"world"}}});
  PerturbConfig p;
  p.floor_friction = 0.3;
  ApplyPerturbation(plain.get(), 1, p, "planner");
  ApplyPerturbation(pairs.get(), 1, p, "planner");
  for (int i = 0; i < pairs->npair; ++i) EXPECT_EQ(pairs->pair_friction[5 * i], 0.3) << i;
  ExpectSameSteps(plain.get(), pairs.get(), 0.0, 200);
}

TEST(ContactPairsTest, ThePlannerModelOfAConfigUsesItsDeclaration) {
  const RunConfig config = LoadRunConfig(
      kConfigs + "walk.yaml", {"model.planner_contacts=[{a: [subtree:trunk], b: [floor]}]"});
  ModelPtr m = LoadPlannerModel(config);
  EXPECT_EQ(m->opt.collision, mjCOL_PAIR);
  EXPECT_EQ(m->npair, 17);  // the root and 4 x (hip, thigh, shin, foot) against the floor
  EXPECT_EQ(m->opt.iterations, config.model.planner_solver.iterations);
  ModelPtr all =
      LoadPlannerModel(LoadRunConfig(kConfigs + "walk.yaml", {"model.planner_contacts=[]"}));
  EXPECT_EQ(all->npair, 0);  // no declaration: every contact, found dynamically
  EXPECT_EQ(all->opt.collision, mjCOL_ALL);
}

std::string LoadError(const std::vector<ContactPairConfig>& declared) {
  try {
    LoadSceneWithContacts(kModels + "flat_planner.xml", "planner", SceneConfig{}, declared);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ContactPairsTest, BadDeclarationsAreRejectedWithWhatTheModelHas) {
  const std::string typo = LoadError({{{"FR_fot"}, {"floor"}}});
  EXPECT_NE(typo.find("model.planner_contacts[0].a"), std::string::npos) << typo;
  EXPECT_NE(typo.find("no geom or body 'FR_fot'"), std::string::npos) << typo;
  EXPECT_NE(typo.find("FR_foot"), std::string::npos) << typo;  // the geoms it has
  EXPECT_NE(typo.find("FR_calf"), std::string::npos) << typo;  // and the bodies
  const std::string subtree = LoadError({{{"trunk"}, {"subtree:legs"}}});
  EXPECT_NE(subtree.find("model.planner_contacts[0].b"), std::string::npos) << subtree;
  EXPECT_NE(subtree.find("no body 'legs'"), std::string::npos) << subtree;
  // The Go1's own geoms do not collide with each other (contype 1, conaffinity 0).
  const std::string none = LoadError({{{"trunk"}, {"floor"}}, {{"FR_foot"}, {"FL_foot"}}});
  EXPECT_NE(none.find("model.planner_contacts[1]"), std::string::npos) << none;
  EXPECT_NE(none.find("lets none of these geoms collide"), std::string::npos) << none;
}

}  // namespace
}  // namespace wbmppi
