// Success predicates (run.success: predicates) against hand-computed cases on a small model, and
// the config errors of each field.
#include "wbmppi/eval/success_predicates.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <memory>
#include <string>

#include "test_models.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/eval/run_settings.h"

namespace wbmppi {
namespace {

// A floor, a free 0.1 m ball (body "ball", site "mark" 0.1 m above its centre) and a box welded
// to the world ("ledge").
constexpr const char* kXml = R"(
<mujoco>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="ledge" pos="3 0 0.2"><geom type="box" size="0.2 0.2 0.2"/></body>
    <body name="ball" pos="0 0 0.1">
      <freejoint/>
      <geom type="sphere" size="0.1" mass="0.4"/>
      <site name="mark" pos="0 0 0.1"/>
    </body>
  </worldbody>
</mujoco>)";

struct PredicatesTest : ::testing::Test {
  void SetUp() override {
    model = testing::FromString(kXml, "predicates");
    m = model.get();
    d = mj_makeData(m);
    root = mj_name2id(m, mjOBJ_BODY, "ball");
  }
  void TearDown() override { mj_deleteData(d); }
  // Puts the ball's centre at (x, y, z), tilted by `tilt` [rad] about x, and runs the position
  // and collision passes.
  void Place(double x, double y, double z, double tilt = 0) {
    d->qpos[0] = x, d->qpos[1] = y, d->qpos[2] = z;
    d->qpos[3] = std::cos(tilt / 2), d->qpos[4] = std::sin(tilt / 2), d->qpos[5] = d->qpos[6] = 0;
    mj_forward(m, d);
  }
  static SuccessPredicateConfig Within(std::vector<double> target, double radius,
                                       PredicateWhen when) {
    SuccessPredicateConfig c;
    c.body = "ball";
    c.target = std::move(target);
    c.radius = radius;
    c.when = when;
    return c;
  }
  ModelPtr model;
  const mjModel* m = nullptr;
  mjData* d = nullptr;
  int root = -1;
};

TEST_F(PredicatesTest, WithinAtTheEndComparesTheLastStepHorizontally) {
  SuccessPredicates p(m, {Within({1.2, 0.0}, 0.25, PredicateWhen::kEnd)}, root);
  Place(1.0, 0.0, 0.1);  // 0.2 m from the target: inside
  p.Update(m, d, 0.0, 0, false);
  EXPECT_TRUE(p.AllMet());
  EXPECT_NEAR(p.within_error(), 0.2, 1e-12);
  Place(2.0, 0.3, 5.0);  // height ignored with a 2-value target: hypot(0.8, 0.3)
  p.Update(m, d, 0.1, 0, false);
  EXPECT_FALSE(p.AllMet());
  EXPECT_NEAR(p.Values()[0].measure, std::hypot(0.8, 0.3), 1e-12);
  EXPECT_EQ(p.Values()[0].name, "within ball");
}

TEST_F(PredicatesTest, WithinInThreeDimensionsCountsHeightAndASiteIsMeasuredAtTheSite) {
  SuccessPredicateConfig c = Within({1.0, 0.0, 0.2}, 0.05, PredicateWhen::kEnd);
  c.body.clear();
  c.site = "mark";  // 0.1 m above the centre
  SuccessPredicates p(m, {c}, root);
  Place(1.0, 0.0, 0.1);  // the site at z 0.2: on the target
  p.Update(m, d, 0.0, 0, false);
  EXPECT_TRUE(p.AllMet());
  EXPECT_NEAR(p.within_error(), 0.0, 1e-12);
  Place(1.0, 0.0, 0.16);  // 0.06 m above: outside 0.05
  p.Update(m, d, 0.1, 0, false);
  EXPECT_FALSE(p.AllMet());
  EXPECT_NEAR(p.within_error(), 0.06, 1e-12);
}

TEST_F(PredicatesTest, WithinAtAnyTimeKeepsTheClosestApproach) {
  SuccessPredicates p(m, {Within({0.0, 0.0}, 0.1, PredicateWhen::kAny)}, root);
  Place(0.5, 0.0, 0.1);
  p.Update(m, d, 0.0, 0, false);
  EXPECT_FALSE(p.AllMet());
  Place(0.05, 0.0, 0.1);
  p.Update(m, d, 0.1, 0, false);
  Place(2.0, 0.0, 0.1);
  p.Update(m, d, 0.2, 0, false);
  EXPECT_TRUE(p.AllMet());
  EXPECT_NEAR(p.Values()[0].measure, 0.05, 1e-12);
  EXPECT_NEAR(p.within_error(), 2.0, 1e-12);  // the current distance
}

TEST_F(PredicatesTest, HoldNeedsAnUnbrokenStretchAndABreakRestartsIt) {
  SuccessPredicateConfig c = Within({0.0, 0.0}, 0.1, PredicateWhen::kHold);
  c.hold_s = 0.5;
  SuccessPredicates p(m, {c}, root);
  // Inside at t = 0.0 .. 0.4 (0.4 s), out at 0.5, inside at 0.6 .. 1.1 (0.5 s).
  for (int k = 0; k <= 11; ++k) {
    Place(k == 5 ? 0.3 : 0.0, 0.0, 0.1);
    p.Update(m, d, 0.1 * k, 0, false);
    if (k == 4) {
      EXPECT_FALSE(p.AllMet()) << "held 0.4 s of 0.5";
    }
    if (k == 10) {
      EXPECT_FALSE(p.AllMet()) << "held 0.4 s since the break";
    }
  }
  EXPECT_TRUE(p.AllMet());
  EXPECT_NEAR(p.Values()[0].measure, 0.5, 1e-9);
}

TEST_F(PredicatesTest, UprightKeepsTheLeastUprightValueOfTheRoot) {
  SuccessPredicateConfig c;
  c.kind = PredicateKind::kUpright;
  c.min_upright = 0.5;
  SuccessPredicates p(m, {c}, root);
  Place(0, 0, 0.1, 0.5);  // cos 0.5 = 0.878
  p.Update(m, d, 0.0, 0, false);
  EXPECT_TRUE(p.AllMet());
  Place(0, 0, 0.1, 70 * M_PI / 180);  // cos 70 deg = 0.342 < 0.5
  p.Update(m, d, 0.1, 0, false);
  Place(0, 0, 0.1, 0.0);  // upright again: the tilt stays counted
  p.Update(m, d, 0.2, 0, false);
  EXPECT_FALSE(p.AllMet());
  EXPECT_NEAR(p.Values()[0].measure, std::cos(70 * M_PI / 180), 1e-9);
}

TEST_F(PredicatesTest, NoFallAndPhaseReachedFollowTheLoopsCounts) {
  SuccessPredicateConfig nofall, phase;
  nofall.kind = PredicateKind::kNoFall;
  phase.kind = PredicateKind::kPhaseReached;
  phase.phase = 2;
  SuccessPredicates p(m, {nofall, phase}, root);
  Place(0, 0, 0.1);
  p.Update(m, d, 0.0, 1, false);
  EXPECT_FALSE(p.AllMet());  // one phase of two
  p.Update(m, d, 0.1, 2, false);
  EXPECT_TRUE(p.AllMet());
  EXPECT_EQ(p.Values()[1].measure, 2);
  p.Update(m, d, 0.2, 2, true);
  EXPECT_FALSE(p.AllMet());
  EXPECT_FALSE(p.Values()[0].value);
  EXPECT_TRUE(p.Values()[1].value);
}

TEST_F(PredicatesTest, ContactWithTheWorldOrABodyAtTheEndOrAnyTime) {
  SuccessPredicateConfig floor_end, floor_any, ledge;
  floor_end.kind = floor_any.kind = ledge.kind = PredicateKind::kContact;
  floor_end.body = floor_any.body = ledge.body = "ball";
  floor_any.when = PredicateWhen::kAny;
  ledge.other = "ledge";  // welded to the world: also "world" for the floor predicates
  ledge.when = PredicateWhen::kAny;
  SuccessPredicates p(m, {floor_end, floor_any, ledge}, root);
  Place(0, 0, 0.099);  // resting on the floor, 1 mm deep
  p.Update(m, d, 0.0, 0, false);
  auto v = p.Values();
  EXPECT_TRUE(v[0].value && v[1].value);
  EXPECT_FALSE(v[2].value);
  Place(0, 0, 1.0);  // in the air
  p.Update(m, d, 0.1, 0, false);
  v = p.Values();
  EXPECT_FALSE(v[0].value);  // not at the end
  EXPECT_TRUE(v[1].value);   // it was once
  Place(2.75, 0, 0.3);       // 0.05 m into the ledge's side (its face at x = 2.8)
  p.Update(m, d, 0.2, 0, false);
  EXPECT_TRUE(p.Values()[2].value);
  EXPECT_TRUE(p.Values()[0].value);  // the ledge is welded to the world
}

TEST_F(PredicatesTest, NamesTheModelCannotResolveAreConfigErrorsListingWhatItHas) {
  SuccessPredicateConfig c = Within({0, 0}, 0.1, PredicateWhen::kEnd);
  c.body = "hand";
  try {
    SuccessPredicates p(m, {Within({0, 0}, 0.1, PredicateWhen::kEnd), c}, root);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run.predicates[1].body"), std::string::npos) << what;
    EXPECT_NE(what.find("'hand'"), std::string::npos) << what;
    EXPECT_NE(what.find("ball"), std::string::npos) << what;  // what it has
  }
  c.body.clear();
  c.site = "tip";
  EXPECT_THROW(SuccessPredicates(m, {c}, root), ConfigError);
  SuccessPredicateConfig contact;
  contact.kind = PredicateKind::kContact;
  contact.body = "ball";
  contact.other = "table";
  EXPECT_THROW(SuccessPredicates(m, {contact}, root), ConfigError);
  SuccessPredicateConfig upright;
  upright.kind = PredicateKind::kUpright;
  try {
    SuccessPredicates p(m, {upright}, -1);  // a fixed-base robot has no root to tilt
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("floating base"), std::string::npos) << e.what();
  }
}

// Loads a `run` section from YAML text; returns the ConfigError's text, "" if it loaded.
std::string RunSectionError(const std::string& yaml) {
  try {
    RunSettings s;
    FieldReader r(YAML::Load(yaml), "run", "test.yaml");
    Visit(r, s);
    r.Finish();
    return "";
  } catch (const ConfigError& e) {
    return e.what();
  }
}

TEST(SuccessPredicateConfigTest, EachFieldErrorNamesTheFieldAndWhatIsAllowed) {
  const auto expect = [](const std::string& yaml, const std::string& field,
                         const std::string& words) {
    const std::string e = RunSectionError(yaml);
    EXPECT_NE(e.find("test.yaml"), std::string::npos) << yaml << " -> " << e;
    EXPECT_NE(e.find(field), std::string::npos) << yaml << " -> " << e;
    EXPECT_NE(e.find(words), std::string::npos) << yaml << " -> " << e;
  };
  EXPECT_EQ(RunSectionError("{success: predicates, predicates: [{kind: no_fall}]}"), "");
  EXPECT_EQ(RunSectionError("{success: predicates, predicates: [{kind: within, body: b, "
                            "target: [1, 2, 3], when: hold, hold_s: 2}]}"),
            "");
  expect("{success: predicates}", "run.predicates", "required by success: predicates");
  expect("{predicates: [{kind: no_fall}]}", "run.predicates", "only with success: predicates");
  expect("{success: predicates, predicates: [{kind: within, body: b}]}", "run.predicates[0].target",
         "2 (x, y: horizontal) or 3");
  expect("{success: predicates, predicates: [{kind: within, target: [0, 0]}]}",
         "run.predicates[0].body", "exactly one of body and site");
  expect("{success: predicates, predicates: [{kind: within, body: b, site: s, target: [0, 0]}]}",
         "run.predicates[0].body", "exactly one of body and site");
  expect("{success: predicates, predicates: [{kind: no_fall}, {kind: contact}]}",
         "run.predicates[1].body", "required by a contact predicate");
  expect("{success: predicates, predicates: [{kind: contact, body: b, when: hold}]}",
         "run.predicates[0].when", "applies only to within");
  expect("{success: predicates, predicates: [{kind: upright, body: b}]}", "run.predicates[0].kind",
         "takes no body");
  expect("{success: predicates, predicates: [{kind: touching}]}", "run.predicates[0].kind",
         "within, upright, no_fall, phase_reached, contact");
  expect(
      "{success: predicates, predicates: [{kind: within, body: b, target: [0, 0], "
      "radius: 0}]}",
      "run.predicates[0].radius", "0.0001");
}

}  // namespace
}  // namespace wbmppi
