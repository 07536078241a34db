// Live tuning: commands reach planner and task between iterations and change what the robot does;
// pause and step. And `wbmppi view` under Xvfb, driven through the GUI's key handler.
#include "wbmppi/loop/live_session.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

namespace wbmppi {
namespace {

namespace fs = std::filesystem;
const std::string kWalk = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";

void Sleep(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// Polls `done` every 10 ms for at most 30 s of wall time (a slow machine only waits longer);
// returns its last value.
template <class F>
bool WaitFor(F done) {
  for (int i = 0; i < 3000 && !done(); ++i) Sleep(0.01);
  return done();
}

TEST(LiveSessionTest, CommandsChangeThePlannerAndTheTaskLive) {
  LiveSession session(LoadRunConfig(kWalk, {"planner.threads=2"}));
  session.Start();
  session.ScaleLambda(0.5);
  session.ScaleWeight(0, 2.0);
  session.ScaleSigma(2.0);
  session.SetSamples(20);
  session.SetHorizon(30);
  session.WaitApplied();
  LiveSnapshot s = session.Snapshot();
  EXPECT_DOUBLE_EQ(s.lambda, 0.05);
  EXPECT_DOUBLE_EQ(s.weights[0], 2.0);
  EXPECT_DOUBLE_EQ(s.sigma0, 0.12);
  EXPECT_EQ(s.samples, 20);
  EXPECT_EQ(s.horizon, 30);
  EXPECT_EQ(s.commands_applied, 5);
  // The rebuilt planner keeps planning: 10 more iterations, however slow the machine (bounded
  // wait).
  const long before = session.Snapshot().iterations;
  EXPECT_TRUE(WaitFor([&] { return session.Snapshot().iterations >= before + 10; }));
  session.Stop();
}

// Waits (bounded: 30 s) until the plant runs a plan with `knots` knots whose last knot lies
// `span` seconds after its start.
bool PlantRuns(LiveSession& session, int knots, double span) {
  auto there = [&] {
    const LiveSnapshot s = session.Snapshot();
    return s.plan_knots == knots && std::abs(s.plan_span_s - span) < 1e-12;
  };
  return WaitFor(there);
}

TEST(LiveSessionTest, HorizonChangesReachThePlantWithTheirKnotTimes) {
  // Direct mode: four longer horizons (the viewer's 'h' four times) used to overflow the plant's
  // plan copy (segmentation fault); the plant must run the new plan with its own knot times.
  LiveSession session(LoadRunConfig(kWalk, {"planner.threads=2", "planner.interpolation=direct"}));
  session.Start();
  for (int h : {45, 50, 55, 60}) session.SetHorizon(h);
  session.WaitApplied();
  EXPECT_EQ(session.Snapshot().horizon, 60);
  EXPECT_TRUE(PlantRuns(session, 60, 59 * 0.01));
  EXPECT_EQ(session.Snapshot().rejected, 0);
  session.Stop();
}

TEST(LiveSessionTest, InvalidLiveChangesAreRejectedWithAMessage) {
  // Cubic: shortening the horizon step by step ('H' twelve times) used to reach 1 and abort the
  // process from the planner thread. Out-of-range values change nothing and say why.
  LiveSession session(LoadRunConfig(kWalk, {"planner.threads=2"}));
  session.Start();
  for (int h = 35; h >= -20; h -= 5) session.SetHorizon(h);
  session.ScaleLambda(-1.0);
  session.ScaleSigma(0.0);
  session.SetSamples(0);
  session.ScaleWeight(99, 2.0);
  session.WaitApplied();
  const LiveSnapshot s = session.Snapshot();
  EXPECT_EQ(s.horizon, 5);       // 35, 30, ..., 5 applied; 0 and below rejected
  EXPECT_EQ(s.rejected, 5 + 4);  // 0, -5, -10, -15, -20 and the four bad factors/values
  EXPECT_NE(s.message.find("term"), std::string::npos) << s.message;
  EXPECT_DOUBLE_EQ(s.lambda, 0.1);
  EXPECT_EQ(s.samples, 30);
  EXPECT_TRUE(PlantRuns(session, 4, 4 * 0.01));  // K 4 over steps 0 .. T-1 = 4
  session.Check();  // the planner thread is still running: nothing to rethrow
  session.Stop();
}

TEST(LiveSessionTest, ThePlannerAlgorithmSwitchesLiveAndUnknownNamesAreRejected) {
  // planner.cem.iterations 2 and planner.annealed.iterations 3 come from the config, so the
  // rollouts per step tell which planner runs: cem 30 x 2, annealed 30 x 3, the others 30.
  LiveSession session(LoadRunConfig(
      kWalk, {"planner.threads=2", "planner.cem.iterations=2", "planner.annealed.iterations=3"}));
  EXPECT_EQ(session.Snapshot().algorithm, "mppi");
  session.Start();
  session.SetAlgorithm("cem");
  session.WaitApplied();
  LiveSnapshot s = session.Snapshot();
  EXPECT_EQ(s.algorithm, "cem");
  EXPECT_EQ(s.rollouts, 60);
  session.CycleAlgorithm(1);  // cem -> annealed_mppi
  session.WaitApplied();
  s = session.Snapshot();
  EXPECT_EQ(s.algorithm, "annealed_mppi");
  EXPECT_EQ(s.rollouts, 90);
  session.CycleAlgorithm(1);  // wraps to mppi
  session.CycleAlgorithm(-1);
  session.CycleAlgorithm(-1);  // annealed_mppi, then cem
  session.SetAlgorithm("gradient_descent");
  session.WaitApplied();
  s = session.Snapshot();
  EXPECT_EQ(s.algorithm, "cem");
  EXPECT_EQ(s.rejected, 1);
  EXPECT_NE(s.message.find("allowed: mppi, predictive_sampling, cem, annealed_mppi"),
            std::string::npos)
      << s.message;
  EXPECT_EQ(s.samples, 30);
  EXPECT_EQ(s.horizon, 40);
  // The switched planner keeps planning (bounded wait, however slow the machine).
  const long before = s.iterations;
  EXPECT_TRUE(WaitFor([&] { return session.Snapshot().iterations >= before + 10; }));
  session.Check();
  session.Stop();
}

// Steps a paused session one planner period at a time, each period only once the planner has
// finished an iteration that began after the period before had ended: every period runs on a plan
// made from its own start state, as in lock step, so what the robot does does not depend on how
// busy the machine is (a slow one only takes longer). Stops when `done` or after `seconds` of
// plant time; false if the session stopped advancing (30 s of wall time without progress).
template <class F>
bool StepLockStepped(LiveSession& session, double seconds, F done) {
  auto wait = [](auto ready) {
    for (int i = 0; i < 30000 && !ready(); ++i) Sleep(0.001);
    return ready();
  };
  const double period = 0.01;  // configs/walk.yaml's 100 Hz
  const double end = session.Snapshot().time + seconds;
  long iterations = session.Snapshot().iterations;
  while (session.Snapshot().time < end - 1e-9 && !done()) {
    if (!wait([&] { return session.Snapshot().iterations >= iterations + 2; })) return false;
    const double t = session.Snapshot().time;
    session.StepOnce();
    if (!wait([&] { return session.Snapshot().time >= t + period - 1e-9; })) return false;
    iterations = session.Snapshot().iterations;
  }
  return true;
}

TEST(LiveSessionTest, AMovedGoalChangesWhereTheRobotWalks) {
  LiveSession session(LoadRunConfig(kWalk, {"planner.threads=2"}));
  session.Start();
  session.TogglePause();  // from here on the plant steps one planned period at a time
  // Phase 0 stands for 0.3 s; phase 1 walks to (1, 0). Move that goal to (0, 1).
  ASSERT_TRUE(StepLockStepped(session, 2.0, [&] { return session.Snapshot().phase >= 1; }));
  ASSERT_EQ(session.Snapshot().phase, 1);
  session.SetGoal(0.0, 1.0);
  session.WaitApplied();
  EXPECT_TRUE(WaitFor([&] { return session.Snapshot().goal[1] == 1.0; }));
  // The robot turns to the new goal and walks there: 4 s of plant time later (1 m at the phase's
  // 0.4 m/s takes 2.5 s) it has gone more than half the way along +y and stayed off the config's
  // own goal's +x. (The planner may run more than one iteration a period, so the path varies a
  // little from run to run: 0.78-1.07 m along y, within 0.17 m of x = 0, in 7 runs, 6 beside two
  // busy loops.)
  ASSERT_TRUE(StepLockStepped(session, 4.0, [] { return false; }));
  const LiveSnapshot s = session.Snapshot();
  EXPECT_GT(s.qpos[1], 0.5) << "trunk at (" << s.qpos[0] << ", " << s.qpos[1] << ")";
  EXPECT_LT(std::abs(s.qpos[0]), 0.3) << "trunk at (" << s.qpos[0] << ", " << s.qpos[1] << ")";
  EXPECT_GT(s.qpos[2], 0.15);  // standing
  session.Stop();
}

TEST(LiveSessionTest, TheViewerRunsTheEstimatorAndDelayCompensationLikeEveryLoop) {
  // The viewer's loop is the loop core's: with the estimator and delay compensation on, it builds
  // (it used to reject the estimator), plans from the estimate and runs without an error on either
  // thread. Whether it reaches the goal depends on the planning rate, so the goal is checked by
  // the xvfb runs in the closing notes, not here; here only that plant time and planning advance.
  LiveSession session(LoadRunConfig(
      kWalk, {"planner.threads=1", "estimator.enabled=true", "planner.compensation.enabled=true",
              "planner.compensation.actuation_delay_s=0.004"}));
  session.Start();
  ASSERT_TRUE(WaitFor([&] { return session.Snapshot().time >= 0.5; }));
  EXPECT_TRUE(WaitFor([&] { return session.Snapshot().iterations >= 5; }));
  session.Check();  // rethrows an error of the plant or the planner thread
  session.Stop();
}

TEST(LiveSessionTest, PauseFreezesThePlantAndStepAdvancesOnePeriod) {
  LiveSession session(LoadRunConfig(kWalk, {"planner.threads=1"}));
  session.Start();
  ASSERT_TRUE(WaitFor([&] { return session.Snapshot().time > 0.2; }));
  session.TogglePause();
  ASSERT_TRUE(WaitFor([&] { return session.Snapshot().paused; }));
  const double t = session.Snapshot().time;
  Sleep(0.3);  // nothing may happen while paused: a fixed span is the check
  EXPECT_EQ(session.Snapshot().time, t);
  EXPECT_TRUE(session.Snapshot().paused);
  session.StepOnce();  // 1 / 100 Hz = 5 plant steps of 0.002 s
  EXPECT_TRUE(WaitFor([&] { return session.Snapshot().time != t; }));
  Sleep(0.1);  // and no further than one period
  EXPECT_NEAR(session.Snapshot().time, t + 0.01, 1e-9);
  session.TogglePause();
  EXPECT_TRUE(WaitFor([&] { return session.Snapshot().time > t + 0.1; }));
  session.Stop();
}

TEST(ViewerTest, WindowUnderXvfbTakesKeysThroughTheGuiHandler) {
  if (std::system("command -v xvfb-run > /dev/null") != 0)
    GTEST_SKIP() << "xvfb-run missing (scripts/setup.sh installs xvfb)";
  const fs::path d = fs::path("/tmp") / ("wbmppi_view_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "keys.txt")
      << "# time key [shift]\n0.3 left\n0.4 left\n0.5 left\n"
         "0.6 l shift\n0.7 =\n0.8 a\n0.9 tab\n1.0 -\n1.1 p\n1.2 p\n1.3 p\n";
  const std::string cmd = "xvfb-run -a -s '-screen 0 800x600x24' " + std::string(WBMPPI_CLI) +
                          " view " + kWalk + " --width 640 --height 480 --duration 2.5 --script " +
                          (d / "keys.txt").string() + " --screenshot " + (d / "shot.ppm").string() +
                          " --status " + (d / "status.json").string() + " > " +
                          (d / "view.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << (d / "view.log");
  // Xvfb's OpenGL is Mesa's software renderer: the window draws plainly, at 10 frames a second.
  std::ifstream view_log(d / "view.log");
  const std::string printed((std::istreambuf_iterator<char>(view_log)), {});
  EXPECT_NE(printed.find("software renderer: plain drawing at 10 frames/s"), std::string::npos)
      << printed;
  std::ifstream js(d / "status.json");
  const nlohmann::json s = nlohmann::json::parse(js);
  EXPECT_NEAR(s["goal"][1].get<double>(), 0.3, 1e-9);  // three 0.1 m steps to the left
  EXPECT_NEAR(s["lambda"].get<double>(), 0.1 / 1.25, 1e-12);
  EXPECT_NEAR(s["weights"][0].get<double>(), 1.25, 1e-12);       // '=' on term 0
  EXPECT_NEAR(s["weights"][1].get<double>(), 2e5 / 1.25, 1e-6);  // tab, then '-' on term 1
  EXPECT_EQ(s["samples"], 35);
  // 'p' three times: mppi -> predictive_sampling -> cem -> annealed_mppi (3 refinements of 35
  // samples); lambda survives the two planners that have none.
  EXPECT_EQ(s["algorithm"], "annealed_mppi");
  EXPECT_EQ(s["rollouts"], 105);
  EXPECT_EQ(s["commands_applied"], 10);  // tab only changes the viewer's selection
  // The screenshot: a 640 x 480 PPM with an actual picture in it.
  std::ifstream ppm(d / "shot.ppm", std::ios::binary);
  std::string magic;
  int w = 0, h = 0, max = 0;
  ppm >> magic >> w >> h >> max;
  ppm.get();
  EXPECT_EQ(magic, "P6");
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 480);
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h * 3);
  ppm.read(reinterpret_cast<char*>(px.data()), px.size());
  double mean = 0, var = 0;
  for (unsigned char v : px) mean += v;
  mean /= px.size();
  for (unsigned char v : px) var += (v - mean) * (v - mean);
  EXPECT_GT(std::sqrt(var / px.size()), 10.0);
}

}  // namespace
}  // namespace wbmppi
