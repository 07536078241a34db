// model.planner_hfield_contact: surface. The one contact of a sphere with a height field's
// triangulated surface against oracles: on a planar slope the exact plane distance and normal (and
// MuJoCo's own prism contacts), on random bumps a point of the surface that no other point of the
// surface is nearer than; and the dispatch: marked models only, copies keep the mark, the plant's
// models collide as MuJoCo does.
#include "wbmppi/plant/height_field_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "alloc_counter.h"
#include "test_models.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/plant/scene.h"

namespace wbmppi {
namespace {

constexpr double kRadius = 0.023;  // a Go1 foot [m]
constexpr double kMargin = 0.01;   // [m]

// A 1 m x 1 m height field of `n` x `n` vertices (spacing 1 / (n - 1) m), elevation scale 0.1 m,
// and a free sphere above it (no geom margin, as the Go1's feet; the surface contact's own margin
// is passed to it directly); `user` adds the geom user value the mark needs.
ModelPtr HeightFieldScene(int n, bool user) {
  const std::string N = std::to_string(n);
  const std::string xml = std::string("<mujoco>\n") + (user ? "  <size nuser_geom=\"1\"/>\n" : "") +
                          R"(  <asset><hfield name="ground" nrow=")" + N + R"(" ncol=")" + N +
                          R"(" size="0.5 0.5 0.1 0.05"/></asset>
  <worldbody>
    <geom name="ground" type="hfield" hfield="ground"/>
    <body name="ball" pos="0 0 0.3">
      <freejoint/>
      <geom name="ball" type="sphere" size="0.023" margin="0" mass="0.1"/>
    </body>
  </worldbody>
</mujoco>)";
  return testing::FromString(xml, "hfield_scene");
}

// Heights z(x, y) [m] written into the grid (vertex (r, c) at x = c dx - 0.5, y = r dy - 0.5).
template <class F>
void FillGrid(mjModel* m, F height) {
  const int n = m->hfield_nrow[0];
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double x = -0.5 + c / double(n - 1), y = -0.5 + r / double(n - 1);
      m->hfield_data[r * n + c] = static_cast<float>(height(x, y) / m->hfield_size[2]);
    }
}

// The grid's surface height at (x, y), by the triangle of its cell that holds the point (each cell
// split along its diagonal from (r, c) to (r + 1, c + 1)).
double SurfaceHeight(const mjModel* m, double x, double y) {
  const int n = m->hfield_nrow[0];
  const double step = 1.0 / (n - 1);
  const int c = std::min(static_cast<int>((x + 0.5) / step), n - 2);
  const int r = std::min(static_cast<int>((y + 0.5) / step), n - 2);
  const double u = (x + 0.5) / step - c, v = (y + 0.5) / step - r;
  auto z = [&](int rr, int cc) { return m->hfield_data[rr * n + cc] * m->hfield_size[2]; };
  if (u >= v) return z(r, c) + u * (z(r, c + 1) - z(r, c)) + v * (z(r + 1, c + 1) - z(r, c + 1));
  return z(r, c) + v * (z(r + 1, c) - z(r, c)) + u * (z(r + 1, c + 1) - z(r + 1, c));
}

struct Placed {
  DataPtr data;
  int hfield, sphere;
};

Placed Place(const mjModel* m, double x, double y, double z) {
  Placed p{DataPtr(mj_makeData(m)), mj_name2id(m, mjOBJ_GEOM, "ground"),
           mj_name2id(m, mjOBJ_GEOM, "ball")};
  p.data->qpos[0] = x, p.data->qpos[1] = y, p.data->qpos[2] = z;
  mj_kinematics(m, p.data.get());
  return p;
}

TEST(HeightFieldContactTest, OnASlopeItIsTheSpheresContactWithThePlane) {
  InstallHeightFieldContact();
  ModelPtr m = HeightFieldScene(21, true);
  // z = 0.05 + 0.05 x - 0.03 y: a plane, so every triangulation of it is the plane itself.
  FillGrid(m.get(), [](double x, double y) { return 0.05 + 0.05 * x - 0.03 * y; });
  const double len = std::sqrt(0.05 * 0.05 + 0.03 * 0.03 + 1);
  const double n[3] = {-0.05 / len, 0.03 / len, 1 / len};
  for (double x = -0.4; x <= 0.4; x += 0.0637)
    for (double y = -0.4; y <= 0.4; y += 0.0711)
      for (double gap : {0.008, 0.001, -0.003, -0.015}) {
        // The centre at distance radius + gap from the plane along its normal.
        const double h = 0.05 + 0.05 * x - 0.03 * y;
        const double cx = x + n[0] * (kRadius + gap), cy = y + n[1] * (kRadius + gap);
        const double cz = h + n[2] * (kRadius + gap);
        Placed p = Place(m.get(), cx, cy, cz);
        mjContact con;
        ASSERT_EQ(
            SphereHeightFieldSurface(m.get(), p.data.get(), &con, p.hfield, p.sphere, kMargin), 1);
        // The grid stores heights as floats (relative error 6e-8 of 0.1 m): 1e-7 m, and 1e-6 in
        // the normal (the slope of two such heights 5 cm apart).
        EXPECT_NEAR(con.dist, gap, 1e-7) << x << " " << y;
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(con.frame[k], n[k], 1e-6);
        // Halfway between the sphere's surface and the plane.
        EXPECT_NEAR(con.pos[0], x + n[0] * gap / 2, 1e-7);
        EXPECT_NEAR(con.pos[2], h + n[2] * gap / 2, 1e-7);
      }
  // Beyond the margin and beyond the grid's edge: no contact.
  mjContact con;
  Placed far = Place(m.get(), 0.1, 0.1, 0.05 + 0.005 + kRadius / n[2] + 0.02);
  EXPECT_EQ(
      SphereHeightFieldSurface(m.get(), far.data.get(), &con, far.hfield, far.sphere, kMargin), 0);
  Placed off = Place(m.get(), 0.6, 0.0, 0.06);
  EXPECT_EQ(
      SphereHeightFieldSurface(m.get(), off.data.get(), &con, off.hfield, off.sphere, kMargin), 0);
}

TEST(HeightFieldContactTest, OnASlopeOneOfMujocosPrismContactsIsIt) {
  // The same slope, unmarked: MuJoCo's prisms. One of its contacts is the surface contact, to
  // MPR's accuracy: mostly within 1e-6 m and 1e-6 in the normal, but where the centre is near a
  // prism's edge MPR's answer blends the edge's (measured: 2.4 degrees and 0.08 mm at 8 mm
  // depth), so 3 degrees and 0.1 mm. Its other contacts are the same sphere seen through the
  // neighbouring prisms, with their edges' normals. (With a geom margin MuJoCo raises the prisms'
  // tops by it, and its depths are then not the surface's; the Go1's feet have none.)
  InstallHeightFieldContact();
  ModelPtr marked = HeightFieldScene(41, true), plain = HeightFieldScene(41, false);
  auto slope = [](double x, double y) { return 0.05 + 0.05 * x - 0.03 * y; };
  FillGrid(marked.get(), slope);
  FillGrid(plain.get(), slope);
  MarkSurfaceContact(marked.get(), "test");
  ASSERT_FALSE(HasSurfaceContact(plain.get(), 0));
  int most = 0;
  for (double x = -0.3; x <= 0.3; x += 0.0913)
    for (double gap : {-0.002, -0.008}) {
      const double y = 0.37 * x,
                   cz = slope(x, y) + (kRadius + gap) * std::sqrt(1 + 0.05 * 0.05 + 0.03 * 0.03);
      Placed a = Place(marked.get(), x, y, cz), b = Place(plain.get(), x, y, cz);
      mj_collision(marked.get(), a.data.get());
      mj_collision(plain.get(), b.data.get());
      ASSERT_EQ(a.data->ncon, 1);
      ASSERT_GE(b.data->ncon, 1);
      most = std::max(most, b.data->ncon);
      // MuJoCo's contact through the prism under the centre: its normal the slope's.
      const mjContact& ours = a.data->contact[0];
      int same = 0;
      double best = -1;
      for (int i = 0; i < b.data->ncon; ++i) {
        const double* f = b.data->contact[i].frame;
        const double dot = f[0] * ours.frame[0] + f[1] * ours.frame[1] + f[2] * ours.frame[2];
        if (dot > best) best = dot, same = i;
      }
      EXPECT_GT(best, std::cos(3 * M_PI / 180)) << x << " gap " << gap;
      EXPECT_NEAR(ours.dist, b.data->contact[same].dist, 1e-4) << x << " gap " << gap;
    }
  EXPECT_GT(most, 1);  // MuJoCo's several contacts where the sphere overlaps several prisms
}

TEST(HeightFieldContactTest, ItSplitsEachCellAlongMujocosDiagonal) {
  // One raised vertex, (r + 1, c) = (10, 9) at 0.05 m, on a level grid. In cell (9, 9) the two
  // ways to split it differ at (u, v) = (0.6, 0.2): along (r, c)-(r + 1, c + 1), MuJoCo's, the
  // triangle there is level; along (r + 1, c)-(r, c + 1) it rises to 0.2 x 5 cm. A sphere resting
  // 1 mm deep on the level triangle (the raised one stays below its surface): MuJoCo's vertical
  // contact and the surface contact are both 1 mm deep.
  InstallHeightFieldContact();
  ModelPtr marked = HeightFieldScene(21, true), plain = HeightFieldScene(21, false);
  for (mjModel* m : {marked.get(), plain.get()}) {
    FillGrid(m, [](double, double) { return 0.0; });
    m->hfield_data[10 * 21 + 9] = static_cast<float>(0.05 / m->hfield_size[2]);
  }
  MarkSurfaceContact(marked.get(), "test");
  const double x = -0.5 + (9 + 0.6) * 0.05, y = -0.5 + (9 + 0.2) * 0.05, z = kRadius - 0.001;
  Placed a = Place(marked.get(), x, y, z), b = Place(plain.get(), x, y, z);
  mj_collision(marked.get(), a.data.get());
  mj_collision(plain.get(), b.data.get());
  ASSERT_EQ(a.data->ncon, 1);
  EXPECT_NEAR(a.data->contact[0].dist, -0.001, 1e-7);
  EXPECT_NEAR(a.data->contact[0].frame[2], 1, 1e-9);
  int vertical = -1;
  for (int i = 0; i < b.data->ncon; ++i)
    if (b.data->contact[i].frame[2] > std::cos(3 * M_PI / 180)) vertical = i;  // MPR, as above
  ASSERT_GE(vertical, 0) << "MuJoCo has no vertical contact: its triangle there is not level";
  EXPECT_NEAR(b.data->contact[vertical].dist, -0.001, 1e-5);
}

TEST(HeightFieldContactTest, OnBumpsNoPointOfTheSurfaceIsNearerThanTheContacts) {
  InstallHeightFieldContact();
  ModelPtr m = HeightFieldScene(21, true);  // 5 cm cells, each bump a few cells wide
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  FillGrid(m.get(), [&](double, double) { return 0.1 * unit(rng); });
  MarkSurfaceContact(m.get(), "test");
  int found = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double x = -0.4 + 0.8 * unit(rng), y = -0.4 + 0.8 * unit(rng);
    const double z = SurfaceHeight(m.get(), x, y) + kRadius * (0.2 + 1.5 * unit(rng));
    Placed p = Place(m.get(), x, y, z);
    mjContact con;
    const int k =
        SphereHeightFieldSurface(m.get(), p.data.get(), &con, p.hfield, p.sphere, kMargin);
    if (k == 0) continue;  // farther than the margin from every triangle
    ++found;
    // The contact's surface point: centre minus (radius + dist) along the normal.
    double q[3];
    for (int i = 0; i < 3; ++i)
      q[i] = p.data->geom_xpos[3 * p.sphere + i] - con.frame[i] * (kRadius + con.dist);
    EXPECT_NEAR(q[2], SurfaceHeight(m.get(), q[0], q[1]), 1e-9) << "not on the surface";
    EXPECT_NEAR(std::sqrt(con.frame[0] * con.frame[0] + con.frame[1] * con.frame[1] +
                          con.frame[2] * con.frame[2]),
                1, 1e-12);
    // Every surface point within 0.1 m, sampled on a 2.5 mm grid and along each cell's edges
    // and diagonal: none nearer to the centre.
    const double nearest = kRadius + con.dist;
    for (double sx = x - 0.1; sx <= x + 0.1; sx += 0.0025)
      for (double sy = y - 0.1; sy <= y + 0.1; sy += 0.0025) {
        if (std::fabs(sx) > 0.5 || std::fabs(sy) > 0.5) continue;
        const double dz = SurfaceHeight(m.get(), sx, sy) - z;
        const double dist = std::sqrt((sx - x) * (sx - x) + (sy - y) * (sy - y) + dz * dz);
        ASSERT_GE(dist, nearest - 1e-12) << "trial " << trial;
      }
  }
  EXPECT_GT(found, 150);
}

TEST(HeightFieldContactTest, ACentreBelowTheSurfaceTakesTheDepthOfTheTriangleUnderIt) {
  InstallHeightFieldContact();
  ModelPtr m = HeightFieldScene(21, true);
  FillGrid(m.get(), [](double x, double y) { return 0.05 + 0.05 * x - 0.03 * y; });
  MarkSurfaceContact(m.get(), "test");
  const double len = std::sqrt(0.05 * 0.05 + 0.03 * 0.03 + 1);
  const double x = 0.123, y = -0.21, h = 0.05 + 0.05 * x - 0.03 * y;
  Placed p = Place(m.get(), x, y, h - 0.01);  // the centre 1 cm below the surface
  mjContact con;
  ASSERT_EQ(SphereHeightFieldSurface(m.get(), p.data.get(), &con, p.hfield, p.sphere, kMargin), 1);
  EXPECT_NEAR(con.dist, -0.01 / len - kRadius, 1e-7);  // float heights, as above
  EXPECT_NEAR(con.frame[2], 1 / len, 1e-6);
}

TEST(HeightFieldContactTest, OnlyMarkedModelsAndTheirCopiesUseIt) {
  InstallHeightFieldContact();
  // A flat 2.5 cm grid: MuJoCo's prisms give a resting foot several contacts, the surface one.
  ModelPtr marked = HeightFieldScene(41, true), plain = HeightFieldScene(41, false);
  MarkSurfaceContact(marked.get(), "test");
  ModelPtr copy(mj_copyModel(nullptr, marked.get()));
  EXPECT_TRUE(HasSurfaceContact(copy.get(), 0));
  for (const mjModel* m : {marked.get(), copy.get(), plain.get()}) {
    Placed p = Place(m, 0.0131, -0.0117, kRadius - 0.003);
    mj_collision(m, p.data.get());
    if (m == plain.get())
      EXPECT_GT(p.data->ncon, 1);
    else
      EXPECT_EQ(p.data->ncon, 1);
  }
  // Unmarkable models, with what is wrong.
  try {
    MarkSurfaceContact(plain.get(), "the test model");
    FAIL() << "a model without room for the mark was marked";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("geom user values"), std::string::npos) << e.what();
  }
  ModelPtr own = HeightFieldScene(21, true);
  own->geom_user[1] = 3;  // the ball's: the MJCF's own user data
  try {
    MarkSurfaceContact(own.get(), "the test model");
    FAIL() << "a model with geom user data of its own was marked";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("user data of its own"), std::string::npos) << e.what();
  }
  ModelPtr none = testing::FromString(
      "<mujoco><size nuser_geom=\"1\"/><worldbody><geom type=\"plane\" size=\"1 1 1\"/>"
      "</worldbody></mujoco>",
      "no_hfield");
  try {
    MarkSurfaceContact(none.get(), "the test model");
    FAIL() << "a model without a height field was marked";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no height field"), std::string::npos) << e.what();
  }
}

TEST(HeightFieldContactTest, TheRoughPlannerIsMarkedAndItsPlantIsNot) {
  RunConfig config = LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/rough.yaml",
                                   {"model.planner_hfield_contact=surface"});
  ModelPtr planner = LoadPlannerModel(config);
  ModelPtr plant = LoadScene(config.model.plant, "plant", config.scene);
  const int terrain = mj_name2id(planner.get(), mjOBJ_GEOM, "terrain");
  EXPECT_TRUE(HasSurfaceContact(planner.get(), terrain));
  EXPECT_FALSE(HasSurfaceContact(plant.get(), mj_name2id(plant.get(), mjOBJ_GEOM, "terrain")));
  // Standing at home on the level start: one contact per foot in the planner.
  DataPtr d(mj_makeData(planner.get()));
  mj_resetDataKeyframe(planner.get(), d.get(), KeyframeId(planner.get(), "home", "planner"));
  d->qpos[2] -= 0.005;  // the feet 5 mm into the ground
  mj_forward(planner.get(), d.get());
  int on_terrain = 0;
  for (int i = 0; i < d->ncon; ++i) on_terrain += d->contact[i].geom1 == terrain;
  EXPECT_EQ(on_terrain, 4);
  // The field on a model without a height field: the error names it.
  RunConfig walk = LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml",
                                 {"model.planner_hfield_contact=surface"});
  try {
    LoadPlannerModel(walk);
    FAIL() << "a planner model without a height field took the surface contact";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner_hfield_contact"), std::string::npos) << e.what();
  }
}

TEST(HeightFieldContactTest, AllocatesNothing) {
  InstallHeightFieldContact();
  ModelPtr m = HeightFieldScene(41, true);
  FillGrid(m.get(),
           [](double x, double y) { return 0.05 + 0.02 * std::sin(20 * x) * std::cos(15 * y); });
  MarkSurfaceContact(m.get(), "test");
  Placed p = Place(m.get(), 0.1, 0.1, 0.07);
  mjContact con;
  long calls = 0;
  testing::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) {
    p.data->geom_xpos[3 * p.sphere] = -0.4 + 0.0008 * i;
    calls += SphereHeightFieldSurface(m.get(), p.data.get(), &con, p.hfield, p.sphere, kMargin);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(calls, 0);
}

}  // namespace
}  // namespace wbmppi
