// Runs the wbmppi executable and checks exit codes, messages and the files a run writes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
const std::string kWalk = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";

struct Result {
  int code = -1;
  std::string output;
};

Result RunCli(const std::string& args) {
  Result r;
  const std::string cmd = std::string(WBMPPI_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string TempDir(const std::string& name) {
  return "/tmp/wbmppi_cli_" + std::to_string(getpid()) + "_" + name;
}

TEST(CliTest, BadInputExitsNonZeroNamingTheProblem) {
  struct Case {
    std::string args, fragment;
  };
  const std::string out = " --out " + TempDir("bad");
  const Case cases[] = {
      {kWalk + " --set planner.samples=0", "planner.samples"},
      {kWalk + " --set planner.lambda=-1", "[1e-09,"},
      {kWalk + " --set planner.knots=1", "[2, horizon]"},
      {kWalk + " --set planner.bogus=1", "unknown field 'planner.bogus'"},
      {"/nonexistent.yaml", "/nonexistent.yaml: file not found"},
      {kWalk + " --set model.planner=/nonexistent.xml", "planner model '/nonexistent.xml'"},
  };
  for (const auto& c : cases) {
    const Result r = RunCli("run " + c.args + out);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find("error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.fragment), std::string::npos) << r.output;
  }
  // An output folder that cannot be created is an I/O error (exit 3) naming the path.
  const Result io = RunCli("run " + kWalk + " --duration 0.1 --out /proc/wbmppi_no_such_dir/x");
  EXPECT_EQ(io.code, 3) << io.output;
  EXPECT_NE(io.output.find("/proc/wbmppi_no_such_dir/x"), std::string::npos) << io.output;
  // bench --states: a missing log is an I/O error naming it; --every must be positive.
  const Result states = RunCli("bench --config " + kWalk + " --states /nonexistent_run_dir");
  EXPECT_EQ(states.code, 3) << states.output;
  EXPECT_NE(states.output.find("/nonexistent_run_dir/log.csv"), std::string::npos) << states.output;
  const Result every = RunCli("bench --config " + kWalk + " --states /tmp --every 0");
  EXPECT_EQ(every.code, 2) << every.output;
  EXPECT_NE(every.output.find("--every"), std::string::npos) << every.output;
  // bench builds its task as run does: the humanoid's keyframe is 'stand', not the Go1's 'home'.
  const Result humanoid = RunCli("bench --config " + std::string(WBMPPI_SOURCE_DIR) +
                                 "/configs/humanoid_stand_pd.yaml --iterations 2 --json");
  EXPECT_EQ(humanoid.code, 0) << humanoid.output;
  EXPECT_NE(humanoid.output.find("\"samples\":18"), std::string::npos) << humanoid.output;
  // bench reduces a walk to its trot phase and keeps the terms that count there: the humanoid
  // walk's terms limited to later phases were once refused as naming phases it no longer had.
  const Result walk = RunCli("bench --config " + std::string(WBMPPI_SOURCE_DIR) +
                             "/configs/humanoid_walk.yaml --iterations 2 --json");
  EXPECT_EQ(walk.code, 0) << walk.output;
  EXPECT_NE(walk.output.find("\"samples\":30"), std::string::npos) << walk.output;
  // bench --stages profiles the humanoid's planner model from its keyframe: 2 rollouts of its
  // horizon 50, its feet on the floor; with --table it is refused.
  const Result stages = RunCli("bench --config " + std::string(WBMPPI_SOURCE_DIR) +
                               "/configs/humanoid_walk.yaml --stages --iterations 2 --json");
  EXPECT_EQ(stages.code, 0) << stages.output;
  EXPECT_NE(stages.output.find("\"steps\":100,"), std::string::npos) << stages.output;
  EXPECT_NE(stages.output.find("\"constraint_us\":"), std::string::npos) << stages.output;
  const Result table = RunCli("bench --config " + kWalk + " --stages --table");
  EXPECT_EQ(table.code, 2) << table.output;
  EXPECT_NE(table.output.find("leave out --table"), std::string::npos) << table.output;
  // Bridge gains: none (the model's), one, or one per actuator; anything else names the config.
  const Result gains =
      RunCli("sim-robot " + kWalk + " --set bridge.controller.kp=[1,2] --out " + TempDir("gains"));
  EXPECT_EQ(gains.code, 2) << gains.output;
  EXPECT_NE(gains.output.find(kWalk + ": field 'bridge.controller.kp': 2 values"),
            std::string::npos)
      << gains.output;
  EXPECT_NE(RunCli("").code, 0);
  EXPECT_NE(RunCli("run").code, 0);
  EXPECT_NE(RunCli("fly " + kWalk).code, 0);
}

TEST(CliTest, TheFixedBaseArmRunsBenchesAndRefusesWhatNeedsAFloatingBase) {
  const std::string arm = std::string(WBMPPI_SOURCE_DIR) + "/configs/arm_push.yaml";
  // bench builds the config's own task kind (it once built a walk task whatever the kind).
  const Result bench = RunCli("bench --config " + arm + " --iterations 3 --threads 1");
  EXPECT_EQ(bench.code, 0) << bench.output;
  EXPECT_NE(bench.output.find("mppi"), std::string::npos) << bench.output;
  const std::string out = " --out " + TempDir("arm");
  const std::pair<std::string, std::string> cases[] = {
      {" --set estimator.enabled=true", "needs a floating base"},
      {" --set task.manipulation.effector=hand", "the model has no site 'hand' (sites: tip)"},
      {" --set task.manipulation.object=table", "'table' is not a free body"},
      {" --set task.kind=dance", "'dance' is not a registered task kind"},
  };
  for (const auto& [sets, fragment] : cases) {
    const Result r = RunCli("run " + arm + sets + out);
    EXPECT_EQ(r.code, 2) << sets << "\n" << r.output;
    EXPECT_NE(r.output.find("arm_push.yaml"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(fragment), std::string::npos) << r.output;
  }
  fs::remove_all(TempDir("arm"));
}

TEST(CliTest, RunWritesConfigLogAndSummary) {
  const std::string dir = TempDir("run");
  fs::remove_all(dir);
  const Result r = RunCli("run " + kWalk + " --duration 0.2 --seed 7 --threads 1 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("planning"), std::string::npos);  // summary printed

  std::ifstream summary(dir + "/summary.json");
  const auto j = nlohmann::json::parse(summary);
  for (const char* key :
       {"success", "fell", "sim_time_s", "time_to_goal_s", "final_position_error_m",
        "planning_ms_mean", "planning_ms_p99", "iterations", "threads"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["iterations"], 20);
  EXPECT_EQ(j["threads"], 1);
  EXPECT_EQ(j["seed"], 7);
  EXPECT_TRUE(j["time_to_goal_s"].is_null());  // 0.2 s is not enough to walk 1 m
  EXPECT_NEAR(j["sim_time_s"].get<double>(), 0.2, 1e-9);

  std::ifstream log(dir + "/log.csv");
  std::string header, line;
  std::getline(log, header);
  EXPECT_EQ(header.rfind("time,phase,goal_x", 0), 0u);
  EXPECT_NE(header.find("q_FR_hip_joint"), std::string::npos);
  EXPECT_NE(header.find("u_RL_calf"), std::string::npos);
  int rows = 0;
  while (std::getline(log, line)) ++rows;
  EXPECT_EQ(rows, 20);

  std::ifstream config(dir + "/config.yaml");
  std::stringstream text;
  text << config.rdbuf();
  EXPECT_NE(text.str().find("seed: 7"), std::string::npos);
  EXPECT_NE(text.str().find("duration_s: 0.2"), std::string::npos);
  // The saved config reproduces the run.
  const Result again = RunCli("run " + dir + "/config.yaml --out " + dir + "/again");
  EXPECT_EQ(again.code, 0) << again.output;
  fs::remove_all(dir);
}

TEST(CliTest, InterruptedEvalKeepsItsFinishedTrialsInEvalJson) {
  // eval and sweep share one process pool: an interrupt stops new trials, ends the running one
  // cleanly and still writes eval.json with every trial that finished.
  const std::string dir = TempDir("eval_sigint");
  fs::remove_all(dir);
  const std::string cmd = std::string(WBMPPI_CLI) + " eval " + kWalk +
                          " --trials 6 --jobs 1 --set run.duration_s=0.3 --out " + dir +
                          " > /dev/null 2>&1 & pid=$!; i=0; while [ ! -s " + dir +
                          "/trial_2/summary.json ] && [ $i -lt 1200 ]; do sleep 0.05; i=$((i+1)); "
                          "done; kill -INT $pid; wait $pid";
  const int status = std::system(("bash -c '" + cmd + "'").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::ifstream in(dir + "/eval.json");
  ASSERT_TRUE(in.good());
  const auto j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_GE(j["finished"].get<int>(), 2);  // seeds 1 and 2 had finished before the interrupt
  EXPECT_LT(j["finished"].get<int>(), 6);
  EXPECT_EQ(j["per_trial"][0]["status"], "ok");
  EXPECT_EQ(j["per_trial"][5]["status"], "not run");
  fs::remove_all(dir);
}

TEST(CliTest, InterruptKeepsTheLogAndWritesASummary) {
  const std::string dir = TempDir("sigint");
  fs::remove_all(dir);
  const std::string cmd = std::string(WBMPPI_CLI) + " run " + kWalk +
                          " --threads 1 --quiet --out " + dir +
                          " > /dev/null 2>&1 & pid=$!; sleep 1.5; kill -INT $pid; wait $pid";
  const int status = std::system(("bash -c '" + cmd + "'").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::ifstream summary(dir + "/summary.json");
  ASSERT_TRUE(summary.good());
  const auto j = nlohmann::json::parse(summary);
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_FALSE(j["success"].get<bool>());
  std::ifstream log(dir + "/log.csv");
  std::string line;
  int rows = -1;
  while (std::getline(log, line)) ++rows;
  EXPECT_EQ(rows, j["iterations"].get<int>());
  EXPECT_GT(rows, 0);
  fs::remove_all(dir);
}

}  // namespace
