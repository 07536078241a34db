// Real-time mode: thread hand-over (run under TSan by scripts/sanitize.sh thread) and loop sanity.
// No timing assertions: how fast the planner runs depends on the machine.
#include "wbmppi/sim/realtime_runner.h"

#include <gtest/gtest.h>

#include <thread>

#include "wbmppi/config/run_config.h"
#include "wbmppi/sim/triple_buffer.h"

namespace wbmppi {
namespace {

TEST(TripleBufferTest, ReaderSeesOnlyWholeValuesInOrderAndTheLastOne) {
  struct Value {
    long a = 0, b = 0;  // always written equal; a torn read would show a != b
  };
  TripleBuffer<Value> buffer(Value{});
  constexpr long kLast = 200000;
  std::thread writer([&] {
    for (long i = 1; i <= kLast; ++i) {
      buffer.back().a = i;
      buffer.back().b = i;
      buffer.Publish();
    }
  });
  long seen = 0;
  while (seen < kLast) {
    if (!buffer.Fetch()) continue;
    const Value& v = buffer.front();
    ASSERT_EQ(v.a, v.b);
    ASSERT_GT(v.a, seen);  // strictly newer than anything seen before
    seen = v.a;
  }
  writer.join();
  EXPECT_EQ(seen, kLast);
  EXPECT_FALSE(buffer.Fetch());  // nothing new after the last value was taken
}

TEST(RealtimeRunnerTest, PlansAndStepsConcurrentlyWithoutFalling) {
  // One second of standing then trotting, with the planner on one thread beside the plant thread.
  RunConfig config =
      LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml",
                    {"run.duration_s=1.0", "planner.threads=1", "run.realtime=true"});
  RealtimeRunner runner(config);
  const RunSummary s = runner.Run();
  ASSERT_TRUE(s.realtime.has_value());
  EXPECT_GE(s.iterations, 1);
  EXPECT_GT(s.realtime->latency_ms_p50, 0.0);
  EXPECT_LE(s.realtime->overruns, s.iterations);
  EXPECT_NEAR(s.sim_time_s, 1.0, 0.02);
  EXPECT_FALSE(s.fell);
}

}  // namespace
}  // namespace wbmppi
