// The box collision filter changes no result: a Go1 stumbling into the stairs steps bit for bit as
// with MuJoCo's own table, and the filter's test is the distance to the box.
#include "wbmppi/plant/box_collision_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {
namespace {

// Steps the stairs plant (every contact, MuJoCo's broad phase) from its keyframe moved to the foot
// of the steps, under large deterministic swings of the servo targets, so that feet, calves,
// thighs, hips and trunk hit the step boxes. Returns qpos and qvel after every step.
// Counts in `touching` the contacts with a step box.
std::vector<double> Stumble(const mjModel* m, int steps, long* touching) {
  DataPtr d(mj_makeData(m));
  mj_resetDataKeyframe(m, d.get(), 0);
  d->qpos[0] = 0.85;  // the front feet a few centimetres before the first riser (x = 1.0 m)
  std::vector<double> out;
  for (int i = 0; i < steps; ++i) {
    for (int a = 0; a < m->nu; ++a)
      d->ctrl[a] = m->key_ctrl[a] + 0.6 * std::sin(0.013 * i * (a + 1) + a) +
                   (a % 3 == 1 ? 0.3 * std::sin(0.002 * i) : 0);
    d->xfrc_applied[6 * 1 + 0] = 40 * std::sin(0.004 * i) + 30;  // the trunk shoved at the steps
    mj_step(m, d.get());
    for (int c = 0; c < d->ncon; ++c)
      for (int g : {d->contact[c].geom1, d->contact[c].geom2}) {
        const char* name = mj_id2name(m, mjOBJ_GEOM, g);
        *touching += name && std::strncmp(name, "step", 4) == 0;
      }
    out.insert(out.end(), d->qpos, d->qpos + m->nq);
    out.insert(out.end(), d->qvel, d->qvel + m->nv);
  }
  return out;
}

TEST(BoxCollisionFilterTest, TheStairsStepBitForBitAsWithMujocosOwnTable) {
  // This test must see MuJoCo's own table first: it loads its model without wbmppi's loaders.
  ASSERT_FALSE(BoxCollisionFilterInstalled())
      << "run this test in its own process (ctest does): a model was loaded before it";
  const std::string path = std::string(WBMPPI_SOURCE_DIR) + "/models/go1/stairs_plant.xml";
  char error[512] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  ASSERT_TRUE(m) << error;
  long touching_before = 0, touching_after = 0;
  const std::vector<double> before = Stumble(m.get(), 3000, &touching_before);
  InstallBoxCollisionFilter();
  ASSERT_TRUE(BoxCollisionFilterInstalled());
  const std::vector<double> after = Stumble(m.get(), 3000, &touching_after);
  ASSERT_EQ(before.size(), after.size());
  EXPECT_EQ(std::memcmp(before.data(), after.data(), before.size() * sizeof(double)), 0);
  EXPECT_EQ(touching_before, touching_after);
  // The run touched the steps, not only the floor: on average at least one contact per step.
  EXPECT_GT(touching_before, 3000);
}

TEST(BoxCollisionFilterTest, ApartMeansTheBoundingSphereIsFartherThanTheMarginFromTheBox) {
  // A rotated box and a sphere geom: ApartFromBox against the distance from the sphere's centre to
  // the box's surface, by dense sampling of its faces (spacing 2 mm, so within 1.5 mm).
  const char* xml = R"(<mujoco><worldbody>
    <geom name="box" type="box" size="0.3 0.1 0.05" pos="0.1 0.2 0.3" euler="20 -35 50"/>
    <body name="s" pos="0 0 1"><freejoint/><geom name="s" type="sphere" size="0.04"/></body>
  </worldbody></mujoco>)";
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  ASSERT_EQ(mj_makeEmptyFileVFS(&vfs, "filter.xml", static_cast<int>(std::strlen(xml))), 0);
  std::memcpy(vfs.filedata[vfs.nfile - 1], xml, std::strlen(xml));
  char error[512] = "";
  ModelPtr m(mj_loadXML("filter.xml", &vfs, error, sizeof(error)));
  mj_deleteVFS(&vfs);
  ASSERT_TRUE(m) << error;
  DataPtr d(mj_makeData(m.get()));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  const double margin = 0.01, radius = 0.04;
  int apart = 0, near = 0;
  for (int t = 0; t < 1500; ++t) {
    d->qpos[0] = 0.1 + u(rng), d->qpos[1] = 0.2 + u(rng), d->qpos[2] = 0.3 + u(rng);
    mj_kinematics(m.get(), d.get());
    const mjtNum* c = d->geom_xpos;  // the box (geom 0)
    const mjtNum* R = d->geom_xmat;
    const mjtNum* p = d->geom_xpos + 3;
    double best = 1e9;
    const double h[3] = {0.3, 0.1, 0.05};
    for (int axis = 0; axis < 3; ++axis)
      for (int sign : {-1, 1}) {
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        for (double s1 = -h[a1]; s1 <= h[a1] + 1e-9; s1 += 0.002)
          for (double s2 = -h[a2]; s2 <= h[a2] + 1e-9; s2 += 0.002) {
            double local[3];
            local[axis] = sign * h[axis], local[a1] = s1, local[a2] = s2;
            double dist2 = 0;
            for (int k = 0; k < 3; ++k) {
              const double w =
                  c[k] + R[3 * k] * local[0] + R[3 * k + 1] * local[1] + R[3 * k + 2] * local[2];
              dist2 += (w - p[k]) * (w - p[k]);
            }
            best = std::min(best, dist2);
          }
      }
    const double surface = std::sqrt(best);  // the centre's distance to the box's surface
    const bool is_apart = ApartFromBox(m.get(), d.get(), 0, 1, margin);
    double local[3], rel[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    mju_mulMatTVec(local, R, rel, 3, 3);
    if (std::fabs(local[0]) < h[0] && std::fabs(local[1]) < h[1] && std::fabs(local[2]) < h[2]) {
      EXPECT_FALSE(is_apart) << "the centre is inside the box";
      continue;
    }
    if (surface > radius + margin + 0.0015) {
      EXPECT_TRUE(is_apart) << surface;
      ++apart;
    }
    if (surface < radius + margin - 0.0015) {
      ++near;  // within the margin of the box (or the centre inside it): never apart
      EXPECT_FALSE(is_apart) << surface;
    }
  }
  EXPECT_GT(apart, 100);
  EXPECT_GT(near, 20);
}

}  // namespace
}  // namespace wbmppi
