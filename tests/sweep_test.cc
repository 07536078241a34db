// Sweep files: validation and expansion; `wbmppi sweep` resumability; `wbmppi plot`.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/sweep/sweep_spec.h"

namespace wbmppi {
namespace {

namespace fs = std::filesystem;

fs::path Dir(const std::string& name) {
  const fs::path d = fs::path("/tmp") / ("wbmppi_sweep_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string SweepFile(const fs::path& dir, const std::string& body) {
  const fs::path p = dir / "sweep.yaml";
  std::ofstream(p) << "configs: {walk: " << WBMPPI_SOURCE_DIR << "/configs/walk.yaml}\n" << body;
  return p.string();
}

void ExpectError(const std::string& body, const std::vector<std::string>& fragments) {
  const fs::path d = Dir("bad");
  try {
    LoadSweep(SweepFile(d, body));
    FAIL() << "no error for:\n" << body;
  } catch (const ConfigError& e) {
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what() << "\nlacks " << f;
  }
}

TEST(SweepSpecTest, BadSweepFilesAreRejectedNamingTheField) {
  ExpectError("", {"sweep.yaml", "field 'grid'", "required"});
  ExpectError("grid: {planner.samples: []}\n", {"grid.planner.samples", "non-empty list"});
  ExpectError("grid: {planner.sampels: [5]}\n",
              {"configs.walk", "unknown field 'planner.sampels'"});
  ExpectError("grid: {planner.samples: [0]}\n", {"planner.samples", "[1, 100000]"});
  ExpectError("grid: {planner.samples: [5]}\nseeds: 0\n", {"field 'seeds'", "[1, 100000]"});
  ExpectError("grid: {planner.samples: [5]}\nplants: [bullet]\n", {"plants[0]", "'bullet'"});
  ExpectError("grid: {planner.samples: [5]}\nsamples: 3\n", {"unknown field", "samples"});
  ExpectError("grid: {planner.samples: [5]}\nset: [planner.lambda=-1]\n", {"planner.lambda"});
  ExpectError("grid: {planner.samples: [5]}\nslurm: --time=1\n", {"field 'slurm'", "list"});
  ExpectError("grid: {planner.samples: [5]}\nslurm: [time=1]\n", {"slurm[0]", "sbatch option"});
  ExpectError("grid: {planner.samples: [5]}\nslurm: [--array=0-3]\n", {"slurm[0]", "array"});
  const fs::path d = Dir("missing");
  std::ofstream(d / "s.yaml") << "configs: {walk: nowhere.yaml}\ngrid: {planner.samples: [5]}\n";
  EXPECT_THROW(LoadSweep((d / "s.yaml").string()), ConfigError);
  EXPECT_THROW(LoadSweep((d / "absent.yaml").string()), ConfigError);
}

TEST(SweepSpecTest, ExpansionIsTheFullProductWithStableUniqueIds) {
  const fs::path d = Dir("expand");
  const SweepSpec s = LoadSweep(SweepFile(
      d,
      "seeds: 3\nseed0: 5\nset: [run.duration_s=1]\n"
      "grid: {planner.samples: [5, 10], planner.interpolation: [zero, linear, cubic]}\n"));
  const std::vector<SweepRun> runs = ExpandSweep(s);
  ASSERT_EQ(runs.size(), 2u * 3u * 3u);
  std::set<std::string> ids;
  for (const SweepRun& r : runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), runs.size());
  // Last key fastest, seeds innermost.
  EXPECT_EQ(runs[0].values[0].second, "5");
  EXPECT_EQ(runs[0].values[1].second, "zero");
  EXPECT_EQ(runs[0].seed, 5u);
  EXPECT_EQ(runs[2].seed, 7u);
  EXPECT_EQ(runs[3].values[1].second, "linear");
  EXPECT_EQ(runs[9].values[0].second, "10");
  EXPECT_EQ(runs[0].sets,
            (std::vector<std::string>{"run.duration_s=1", "plant.engine=mujoco",
                                      "planner.samples=5", "planner.interpolation=zero"}));
  EXPECT_EQ(ExpandSweep(s)[7].id, runs[7].id);  // stable: reruns find their folders
  EXPECT_EQ(DefaultValue(s.configs[0].second, "planner.samples"), "30");
}

// Variants (named override lists, e.g. planners at equal budgets) sweep as one leading column,
// multiplied with the grid; a task's own `set` applies to that task's runs only.
TEST(SweepSpecTest, VariantsAndPerTaskOverridesExpandInOrder) {
  const fs::path d = Dir("variants");
  const std::string cfg = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";
  std::ofstream(d / "s.yaml")
      << "configs:\n  walk: " << cfg << "\n  fast: {config: " << cfg
      << ", set: ['task.goals[1].speed=0.8']}\n"
      << "seeds: 2\nvariants:\n  ps: [planner.algorithm=predictive_sampling]\n"
      << "  cem: [planner.algorithm=cem, planner.samples=15, "
         "planner.cem.iterations=2]\n"
      << "grid: {planner.horizon: [20, 40]}\n";
  const SweepSpec s = LoadSweep((d / "s.yaml").string());
  const std::vector<SweepRun> runs = ExpandSweep(s);
  ASSERT_EQ(runs.size(), 2u * 2u * 2u * 2u);  // tasks x variants x grid x seeds
  std::set<std::string> ids;
  for (const SweepRun& r : runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), runs.size());
  EXPECT_EQ(runs[0].values, (std::vector<std::pair<std::string, std::string>>{
                                {"variant", "ps"}, {"planner.horizon", "20"}}));
  EXPECT_EQ(runs[4].values[0].second, "cem");
  EXPECT_EQ(runs[4].sets, (std::vector<std::string>{
                              "plant.engine=mujoco", "planner.algorithm=cem", "planner.samples=15",
                              "planner.cem.iterations=2", "planner.horizon=20"}));
  EXPECT_EQ(runs[8].task, "fast");
  EXPECT_EQ(runs[8].sets.front(), "task.goals[1].speed=0.8");
  std::ofstream(d / "bad.yaml") << "configs: {walk: " << cfg
                                << "}\nvariants: {cem: [planner.cem.elite_fraction=0]}\n";
  try {
    LoadSweep((d / "bad.yaml").string());
    FAIL() << "no error for a bad variant";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.cem.elite_fraction"), std::string::npos)
        << e.what();
  }
}

TEST(SweepSpecTest, LevelsAreASecondNamedDimensionAfterTheVariants) {
  // The transfer table's shape: variants (planners) x levels (plant perturbations, one of them
  // empty: the nominal plant), each level's overrides after the variant's.
  const fs::path d = Dir("levels");
  const std::string cfg = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";
  std::ofstream(d / "s.yaml") << "configs: {walk: " << cfg << "}\nseeds: 2\n"
                              << "variants:\n  plain: [planner.robust.models=1]\n"
                              << "  robust: [planner.robust.models=3]\n"
                              << "levels:\n  nominal: []\n"
                              << "  heavy: [plant.perturb.payload_kg=1.5]\n";
  const std::vector<SweepRun> runs = ExpandSweep(LoadSweep((d / "s.yaml").string()));
  ASSERT_EQ(runs.size(), 2u * 2u * 2u);  // variants x levels x seeds
  std::set<std::string> ids;
  for (const SweepRun& r : runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), runs.size());
  EXPECT_EQ(runs[2].values, (std::vector<std::pair<std::string, std::string>>{{"variant", "plain"},
                                                                              {"level", "heavy"}}));
  EXPECT_EQ(runs[6].sets,
            (std::vector<std::string>{"plant.engine=mujoco", "planner.robust.models=3",
                                      "plant.perturb.payload_kg=1.5"}));
  EXPECT_EQ(runs[0].sets.size(), 2u);  // the empty level adds nothing
  std::ofstream(d / "bad.yaml") << "configs: {walk: " << cfg
                                << "}\nlevels: {slippery: [plant.perturb.floor_friction=9]}\n";
  try {
    LoadSweep((d / "bad.yaml").string());
    FAIL() << "no error for a bad level";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("plant.perturb.floor_friction"), std::string::npos)
        << e.what();
  }
}

int Cli(const std::string& args) {
  const int status = std::system((std::string(WBMPPI_CLI) + " " + args).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::map<std::string, fs::file_time_type> Summaries(const fs::path& runs) {
  std::map<std::string, fs::file_time_type> m;
  if (!fs::exists(runs)) return m;
  for (const auto& e : fs::directory_iterator(runs))
    if (fs::exists(e.path() / "summary.json"))
      m[e.path().filename()] = fs::last_write_time(e.path() / "summary.json");
  return m;
}

TEST(SweepCommandTest, InterruptedSweepResumesWithoutRepeatingOrLosingRuns) {
  const fs::path d = Dir("resume");
  const std::string sweep = SweepFile(d,
                                      "seeds: 4\nset: [run.duration_s=0.6, planner.samples=8]\n"
                                      "grid: {planner.lambda: [0.1, 0.2]}\n");
  const fs::path out = d / "out";
  // Start it, interrupt once two runs have finished.
  const pid_t pid = fork();
  if (pid == 0) {
    execl(WBMPPI_CLI, WBMPPI_CLI, "sweep", sweep.c_str(), "--jobs", "1", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (Summaries(out / "runs").size() < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::map<std::string, fs::file_time_type> before;
  for (const auto& [id, t] : Summaries(out / "runs")) {
    std::ifstream in(out / "runs" / id / "summary.json");
    std::stringstream ss;
    ss << in.rdbuf();
    if (ss.str().find("\"interrupted\": true") == std::string::npos) before[id] = t;
  }
  ASSERT_GE(before.size(), 2u);
  ASSERT_LT(before.size(), 8u) << "the sweep finished before it could be interrupted";

  ASSERT_EQ(Cli("sweep " + sweep + " --jobs 2 --out " + out.string() + " > /dev/null 2>&1"), 0);
  const auto after = Summaries(out / "runs");
  EXPECT_EQ(after.size(), 8u);
  for (const auto& [id, t] : before) {
    ASSERT_TRUE(after.count(id));
    EXPECT_EQ(after.at(id), t) << id << " was run again";
  }
  // One row per run, each (lambda, seed) exactly once.
  std::ifstream csv(out / "results.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "planner.lambda,seed,plant,cost,success,fell,planning_ms_mean,time_to_goal_s");
  std::set<std::string> keys;
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    keys.insert(line.substr(0, line.find(",mujoco")));
    const double cost = std::stod(line.substr(line.find(",mujoco,") + 8));
    EXPECT_GT(cost, 0) << line;  // a real closed-loop cost was recorded
  }
  EXPECT_EQ(rows, 8);
  EXPECT_EQ(keys.size(), 8u);

  // A job list of nothing left to do is empty; of a fresh folder, one line per run.
  EXPECT_EQ(Cli("sweep " + sweep + " --emit parallel --out " + out.string() +
                " | grep -c . | grep -qx 0"),
            0);
  EXPECT_EQ(Cli("sweep " + sweep + " --emit parallel --out " + (d / "fresh").string() +
                " | grep -c \"'run'\" | grep -qx 8"),
            0);
}

TEST(PlotCommandTest, DrawsAPngFromSweepResults) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0)
    GTEST_SKIP() << "python3-matplotlib missing (scripts/setup.sh installs it)";
  const fs::path d = Dir("plot");
  std::ofstream csv(d / "results.csv");
  csv << "planner.rate_hz,seed,plant,cost,success,fell,planning_ms_mean\n";
  for (int rate : {10, 50, 100})
    for (int seed = 1; seed <= 3; ++seed)
      csv << rate << "," << seed << ",mujoco," << 1000.0 / rate + seed << ",1,0,10\n";
  csv.close();
  const fs::path png = d / "fig.png";
  ASSERT_EQ(Cli("plot " + (d / "results.csv").string() + " --out " + png.string() + " > " +
                (d / "plot.txt").string()),
            0);
  std::ifstream f(png, std::ios::binary);
  char magic[8] = {};
  f.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_GT(fs::file_size(png), 10000u);
  std::ifstream txt(d / "plot.txt");
  std::stringstream ss;
  ss << txt.rdbuf();
  EXPECT_NE(ss.str().find("minimum mean cost at planner.rate_hz=100"), std::string::npos)
      << ss.str();
  EXPECT_NE(Cli("plot " + (d / "absent.csv").string() + " --out " + png.string() + " 2>/dev/null"),
            0);
}

// Every shipped sweep file loads, and every run it expands to resolves to a valid config (its
// overrides name real fields within their ranges), so a sweep cannot fail hours into its runs.
TEST(SweepSpecTest, EveryShippedSweepExpandsToValidConfigs) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(WBMPPI_SOURCE_DIR "/sweeps")) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const SweepSpec spec = LoadSweep(entry.path().string());
    std::set<std::string> checked;
    for (const SweepRun& run : ExpandSweep(spec)) {
      std::string key = run.config;
      for (const std::string& s : run.sets) key += "\n" + s;
      if (!checked.insert(key).second) continue;  // the seeds of one cell share their config
      EXPECT_NO_THROW(LoadRunConfig(run.config, run.sets)) << entry.path() << ": " << run.id;
    }
    EXPECT_FALSE(checked.empty()) << entry.path();
  }
  EXPECT_GE(files, 8);
}

}  // namespace
}  // namespace wbmppi
