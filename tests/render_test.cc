// Headless rendering: frames show the robot where it is; re-rendering a run from its log gives
// the frames rendered during the run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/render/offscreen_renderer.h"

namespace wbmppi {
namespace {

namespace fs = std::filesystem;

// Fraction of pixels in [x0, x1) x [y0, y1) (fractions of the frame) differing by more than 30
// in some channel.
double Changed(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int w, int h,
               double x0, double x1, double y0, double y1) {
  int n = 0, changed = 0;
  for (int y = static_cast<int>(y0 * h); y < static_cast<int>(y1 * h); ++y)
    for (int x = static_cast<int>(x0 * w); x < static_cast<int>(x1 * w); ++x) {
      ++n;
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * w + x);
      for (int c = 0; c < 3; ++c)
        if (std::abs(int(a[i + c]) - int(b[i + c])) > 30) {
          ++changed;
          break;
        }
    }
  return n ? double(changed) / n : 0;
}

TEST(RenderTest, OffscreenFrameShowsTheRobotInTheMiddleOfTheView) {
  ModelPtr m = LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go1/flat_plant.xml", "flat");
  DataPtr d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), KeyframeId(m.get(), "home", "test"));
  mj_forward(m.get(), d.get());
  VideoConfig vc;
  vc.width = 160;
  vc.height = 120;
  vc.distance = 1.5;
  OffscreenRenderer r(m.get(), vc, -1);
  r.SetFixedCamera({0, 0, 0.2});  // the camera looks at the robot's root
  std::vector<std::uint8_t> with, without;
  r.Render(d.get(), Markers{}, &with);
  ASSERT_EQ(with.size(), 160u * 120u * 3u);
  double mean = 0, var = 0;
  for (std::uint8_t v : with) mean += v;
  mean /= with.size();
  for (std::uint8_t v : with) var += (v - mean) * (v - mean);
  EXPECT_GT(std::sqrt(var / with.size()), 10.0) << "blank frame";
  d->qpos[0] = 50;  // the robot far out of view
  mj_forward(m.get(), d.get());
  r.Render(d.get(), Markers{}, &without);
  // The robot covers much of the centre and nothing of the top corners (sky and far floor).
  EXPECT_GT(Changed(with, without, 160, 120, 0.35, 0.65, 0.3, 0.7), 0.3);
  EXPECT_LT(Changed(with, without, 160, 120, 0.0, 0.15, 0.0, 0.15), 0.01);
  EXPECT_LT(Changed(with, without, 160, 120, 0.85, 1.0, 0.0, 0.15), 0.01);
  // The goal marker is drawn where asked: a frame with it differs only near the centre.
  Markers goal;
  goal.has_goal = true;
  goal.goal = {0, 0, 0.2};
  std::vector<std::uint8_t> marked;
  r.Render(d.get(), goal, &marked);
  EXPECT_GT(Changed(marked, without, 160, 120, 0.4, 0.6, 0.4, 0.6), 0.05);
  EXPECT_LT(Changed(marked, without, 160, 120, 0.0, 0.3, 0.0, 0.3), 0.001);
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void RunAndRerender(const std::string& name, const std::string& extra) {
  const fs::path dir = fs::path("/tmp") / ("wbmppi_render_" + name + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string cli = WBMPPI_CLI, walk = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";
  const std::string sets = " --set video.width=200 --set video.height=150" + extra;
  ASSERT_EQ(std::system((cli + " run " + walk + " --duration 0.5 --quiet" + sets + " --out " +
                         (dir / "run").string() + " --video " + (dir / "run.mp4").string() +
                         " > /dev/null")
                            .c_str()),
            0);
  ASSERT_EQ(std::system((cli + " render " + (dir / "run").string() + " --video " +
                         (dir / "again.mp4").string() + " > /dev/null")
                            .c_str()),
            0);
  const std::string during = Slurp(dir / "run" / "frames.txt");
  const std::string after = Slurp(dir / "run" / "frames.txt.render");
  // Rows are logged at 0, 0.01, ..., 0.49 s: frames at k / 30 s for k = 0 .. 14.
  EXPECT_EQ(std::count(during.begin(), during.end(), '\n'), 15);
  EXPECT_EQ(during, after);
  EXPECT_GT(fs::file_size(dir / "run.mp4"), 1000u);
  EXPECT_GT(fs::file_size(dir / "again.mp4"), 1000u);
}

TEST(RenderTest, RerenderingARunFromItsLogGivesTheSameFrames) { RunAndRerender("sync", ""); }

// Real time: rows are queued during the run and rendered after it (video.defer_in_realtime), so
// the planner gets every core; the frames are again those of the log.
TEST(RenderTest, RealTimeVideoIsRenderedFromTheSameRows) { RunAndRerender("rt", " --realtime"); }

}  // namespace
}  // namespace wbmppi
