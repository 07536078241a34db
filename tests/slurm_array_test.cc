// The Slurm job array's pieces that need no Slurm: the script (run here by bash, one array index
// at a time), squeue and sbatch output parsing, and the progress line. The real scheduler is in
// tests/slurm_sweep_test.sh.
#include "../apps/slurm_array.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../apps/progress_line.h"

namespace wbmppi::app {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SlurmArrayTest, EachArrayIndexRunsItsOwnCommandWithItsQuotingIntact) {
  const fs::path d = fs::path("/tmp") / ("wbmppi_array_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  // Arguments with spaces, single and double quotes, $ and a backslash survive both quotings.
  const std::vector<std::string> commands = {
      "printf '%s|' 'a b' \"it's\" > " + (d / "0.txt").string(),
      "printf '%s|' '$HOME' 'x\\y' '\"q\"' > " + (d / "1.txt").string(),
      "echo three > " + (d / "2.txt").string()};
  const std::string script = ArrayScript(commands, {"--job-name=t", "--time=1:00"}, "a test");
  EXPECT_NE(script.find("#SBATCH --job-name=t\n#SBATCH --time=1:00\n#SBATCH --array=0-2\n"),
            std::string::npos)
      << script;
  std::ofstream(d / "array.sh") << script;
  for (int i = 0; i < 3; ++i) {
    const std::string cmd =
        "SLURM_ARRAY_TASK_ID=" + std::to_string(i) + " bash " + (d / "array.sh").string();
    ASSERT_EQ(std::system(cmd.c_str()), 0) << script;
  }
  EXPECT_EQ(Read(d / "0.txt"), "a b|it's|");
  EXPECT_EQ(Read(d / "1.txt"), "$HOME|x\\y|\"q\"|");
  EXPECT_EQ(Read(d / "2.txt"), "three\n");
  // A failing task fails its array task (set -e), so Slurm records it as FAILED.
  std::ofstream(d / "fail.sh") << ArrayScript({"false", "true"}, {}, "fail");
  EXPECT_NE(std::system(("SLURM_ARRAY_TASK_ID=0 bash " + (d / "fail.sh").string()).c_str()), 0);
  EXPECT_EQ(std::system(("SLURM_ARRAY_TASK_ID=1 bash " + (d / "fail.sh").string()).c_str()), 0);
  fs::remove_all(d);
}

TEST(SlurmArrayTest, SqueueAndSbatchOutputIsParsedAndOtherLinesSkipped) {
  const auto s = ParseSqueue(
      "0|COMPLETED\n1|RUNNING\n 12|PENDING \nN/A|RUNNING\n3|\n|RUNNING\n"
      "squeue: error: something\n7|CANCELLED\n");
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s.at(0), "COMPLETED");
  EXPECT_EQ(s.at(1), "RUNNING");
  EXPECT_EQ(s.at(12), "PENDING");
  EXPECT_EQ(s.at(7), "CANCELLED");
  for (const char* a : {"PENDING", "RUNNING", "COMPLETING", "CONFIGURING", "SUSPENDED", "REQUEUED"})
    EXPECT_TRUE(ActiveState(a)) << a;
  for (const char* e : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED",
                        "OUT_OF_MEMORY", "BOOT_FAIL", "DEADLINE", ""})
    EXPECT_FALSE(ActiveState(e)) << e;
  EXPECT_EQ(ParseJobId("123\n"), "123");
  EXPECT_EQ(ParseJobId("sbatch: warning: x\n4567;cluster\n"), "4567");
  EXPECT_EQ(ParseJobId("sbatch: error: Batch job submission failed\n"), "");
}

TEST(ProgressLineTest, CountsElapsedAndTimeLeftFromTheThroughput) {
  ProgressLine line(8, "runs");
  Progress p;
  p.done = 2;
  p.running = 2;
  p.queued = 4;
  p.failed = 1;
  // 2 of 8 ended in 60 s: 6 left at 30 s each.
  EXPECT_EQ(line.Text(p, 60.0),
            "  [######..................] 2/8 runs done, 2 running, 4 queued, 1 failed  elapsed "
            "1m00s  left ~3m00s");
  p = {};
  EXPECT_EQ(line.Text(p, 5.0),
            "  [........................] 0/8 runs done, 0 running, 0 failed  elapsed 0m05s  "
            "left ?");
  EXPECT_EQ(Duration(3 * 3600 + 125), "3h02m");
}

}  // namespace
}  // namespace wbmppi::app
