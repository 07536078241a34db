#include "wbmppi/identify/model_identifier.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/closed_loop.h"
#include "wbmppi/loop/sync_runner.h"
#include "wbmppi/plant/simulated_plant.h"

namespace wbmppi {
namespace {

constexpr int kPayload = static_cast<int>(IdentifiedParameter::kPayload);
constexpr int kKp = static_cast<int>(IdentifiedParameter::kKpScale);
constexpr int kFriction = static_cast<int>(IdentifiedParameter::kFloorFriction);
constexpr int kDelay = static_cast<int>(IdentifiedParameter::kDelay);
constexpr int kPayloadX = static_cast<int>(IdentifiedParameter::kPayloadX);
constexpr int kPayloadY = static_cast<int>(IdentifiedParameter::kPayloadY);

RunConfig Walk(const std::vector<std::string>& overrides = {}) {
  return LoadRunConfig(std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml", overrides);
}

// The Go1's plant stepped with joint targets that swing about the keyframe (each joint its own
// frequency, so gains, payload and delay all show in the motion), the identifier fed with the
// commands sent and the states measured. The identifier's model is the plant's own model file:
// the answer is the plant's perturbation, exactly.
struct SwingFixture {
  RunConfig config;
  std::unique_ptr<SimulatedPlant> plant;
  std::unique_ptr<ModelIdentifier> identifier;
  std::vector<double> home;

  explicit SwingFixture(const std::vector<std::string>& overrides, bool reads_estimate = false)
      : config(Walk(overrides)) {
    plant = std::make_unique<SimulatedPlant>(PlantSetupOf(config));
    ModelPtr model = LoadPlantModel(PlantSetupOf(config));
    const mjData* d = plant->data();
    home.assign(d->ctrl, d->ctrl + plant->model()->nu);
    identifier = std::make_unique<ModelIdentifier>(model.get(), plant->robot().root_body,
                                                   config.identify, d->ctrl, reads_estimate);
    identifier->Reset(d->qpos, d->qvel, d->time);
  }
  // The plant's stream over `seconds` with the swing (amplitude 0: the keyframe's targets held):
  // per plant step the command sent, then qpos, qvel and time.
  std::vector<double> Record(double seconds, double amplitude) {
    const int nu = plant->model()->nu, nq = plant->model()->nq, nv = plant->model()->nv;
    Plan plan(SplineBasis(Interpolation::kZero, {0.0}), nu);
    const int steps = static_cast<int>(std::lround(seconds / plant->timestep()));
    std::vector<double> stream;
    for (int k = 0; k < steps; ++k) {
      const double t = plant->time();
      for (int i = 0; i < nu; ++i)
        plan.knot_values()[i] = home[i] + amplitude * std::sin(2 * M_PI * (1.0 + 0.37 * i) * t);
      plan.set_start_time(t);
      plant->Step(plan);
      const mjData* d = plant->data();
      stream.insert(stream.end(), plant->sent_ctrl(), plant->sent_ctrl() + nu);
      stream.insert(stream.end(), d->qpos, d->qpos + nq);
      stream.insert(stream.end(), d->qvel, d->qvel + nv);
      stream.push_back(d->time);
    }
    return stream;
  }
  // Feeds a recorded stream to the identifier.
  void Feed(const std::vector<double>& stream) {
    const int nu = plant->model()->nu, nq = plant->model()->nq, nv = plant->model()->nv;
    const std::size_t row = nu + nq + nv + 1;
    for (std::size_t k = 0; k + row <= stream.size(); k += row) {
      const double* r = stream.data() + k;
      identifier->Step(r, r + nu, r + nu + nq, r[nu + nq + nv]);
    }
  }
  void Run(double seconds, double amplitude) { Feed(Record(seconds, amplitude)); }
  // What an estimator makes of the stream: each state's root height, roll and pitch off by a
  // smooth error of about 0.6 mm and 0.06 degrees RMS (an EKF's on the walk, docs), the rest true.
  std::vector<double> Estimated(std::vector<double> stream) const {
    const int nu = plant->model()->nu, nq = plant->model()->nq, nv = plant->model()->nv;
    const std::size_t row = nu + nq + nv + 1;
    for (std::size_t k = 0; k + row <= stream.size(); k += row) {
      double* q = stream.data() + k + nu;
      const double t = stream[k + row - 1];
      q[2] += 6e-4 * std::sin(2 * M_PI * 1.3 * t) + 5e-4 * std::sin(2 * M_PI * 3.1 * t + 1);
      const double tilt[3] = {1e-3 * std::sin(2 * M_PI * 0.9 * t + 2),
                              1e-3 * std::sin(2 * M_PI * 2.3 * t + 3), 0};
      mju_quatIntegrate(q + 3, tilt, 1.0);
    }
    return stream;
  }
};

TEST(ModelIdentifierTest, StartedAtAKnownPlantsValuesTheFitStaysThereExactly) {
  // Each range starts at the plant's value (the fit starts from the nominal value clamped into
  // its range): the model then predicts every window of the plant exactly (payload, gains, the
  // floor's friction and contact priority, the delay's command ring as plant.perturb applies
  // them), each window's linearised measurement is J theta_true, and the estimate never moves.
  SwingFixture f({"identify.enabled=true", "plant.perturb.payload_kg=1.5",
                  "plant.perturb.kp_scale=0.85", "plant.perturb.floor_friction=0.5",
                  "plant.perturb.actuation_delay_s=0.01", "identify.payload_range_kg=[1.5, 3]",
                  "identify.kp_scale_range=[0.5, 0.85]", "identify.floor_friction_range=[0.2, 0.5]",
                  "identify.actuation_delay_range_s=[0.01, 0.04]"});
  f.Run(1.0, 0.15);
  const IdentifyEstimate& e = f.identifier->estimate();
  EXPECT_NEAR(e.mean[kPayload], 1.5, 1e-9);
  EXPECT_NEAR(e.mean[kKp], 0.85, 1e-9);
  EXPECT_NEAR(e.mean[kFriction], 0.5, 1e-9);
  EXPECT_NEAR(e.mean[kDelay], 0.01, 1e-12);
  EXPECT_EQ(e.windows, 100);  // 500 plant steps in windows of 5
}

TEST(ModelIdentifierTest, FromTheNominalModelTheFitFindsAKnownPlant) {
  // From the nominal values (no payload, gain scale 1, the floor's 0.8, no delay), 4 s of the
  // swing (0.3 rad). Measured: payload 1.5005 kg, gain 0.8500, friction 0.4996 without a delay, and
  // with the 10 ms delay (and no payload or gain change) delay 10.06 ms, gain 1.0013, friction
  // 0.506. The bounds are about three times those errors and a small fraction of each range (5 kg,
  // 1, 1.3, 40 ms).
  {
    SwingFixture f({"identify.enabled=true", "plant.perturb.payload_kg=1.5",
                    "plant.perturb.kp_scale=0.85", "plant.perturb.floor_friction=0.5"});
    f.Run(4.0, 0.3);
    const IdentifyEstimate& e = f.identifier->estimate();
    EXPECT_NEAR(e.mean[kPayload], 1.5, 0.02);
    EXPECT_NEAR(e.mean[kKp], 0.85, 0.002);
    EXPECT_NEAR(e.mean[kFriction], 0.5, 0.005);
    EXPECT_NEAR(e.mean[kDelay], 0.0, 2e-4);
    for (int p = 0; p < kIdentifiedParameters; ++p)
      EXPECT_EQ(e.identified[p], e.estimated[p]) << IdentifiedParameterName(p);
    EXPECT_FALSE(e.estimated[kPayloadX] || e.estimated[kPayloadY]);  // off by default
    // The planner takes the identified payload and gains; friction and delay stay nominal unless
    // identify.plan_floor_friction / plan_actuation_delay (off by default).
    EXPECT_EQ(e.planned[kPayload], e.mean[kPayload]);
    EXPECT_EQ(e.planned[kKp], e.mean[kKp]);
    EXPECT_EQ(e.planned[kFriction], 0.8);  // the model's floor
    EXPECT_EQ(e.planned[kDelay], 0.0);
    const bool* mask = f.identifier->planned_mask();
    EXPECT_TRUE(mask[kPayload] && mask[kKp] && !mask[kFriction] && !mask[kDelay]);
  }
  {
    SwingFixture f({"identify.enabled=true", "plant.perturb.floor_friction=0.5",
                    "identify.plan_floor_friction=true", "identify.plan_actuation_delay=true"});
    f.Run(1.0, 0.3);
    const IdentifyEstimate& e = f.identifier->estimate();
    EXPECT_TRUE(e.identified[kFriction]);
    EXPECT_EQ(e.planned[kFriction], e.mean[kFriction]);
    EXPECT_TRUE(f.identifier->planned_mask()[kFriction]);
  }
  {
    SwingFixture f({"identify.enabled=true", "plant.perturb.floor_friction=0.5",
                    "plant.perturb.actuation_delay_s=0.01"});
    f.Run(4.0, 0.3);
    const IdentifyEstimate& e = f.identifier->estimate();
    EXPECT_NEAR(e.mean[kDelay], 0.01, 2e-4);
    EXPECT_NEAR(e.mean[kKp], 1.0, 0.005);
    EXPECT_NEAR(e.mean[kFriction], 0.5, 0.02);
    EXPECT_NEAR(e.mean[kPayload], 0.0, 0.05);
  }
}

TEST(ModelIdentifierTest, ANominalPlantIsPlannedOnTheNominalModelExactly) {
  // The swing of the nominal plant identifies every parameter at its nominal value, up to
  // rounding (the fit's steps are not exactly zero): the planner takes none of them, since none
  // lies more than identify.plan_min_deviation_std (3) stds from the nominal. With the test off
  // (0) it takes every identified one, the values a rounding error away from the nominal.
  for (const double min_std : {3.0, 0.0}) {
    SwingFixture f({"identify.enabled=true", "identify.plan_floor_friction=true",
                    "identify.plan_actuation_delay=true",
                    "identify.plan_min_deviation_std=" + std::to_string(min_std)});
    f.Run(2.0, 0.3);
    const IdentifyEstimate& e = f.identifier->estimate();
    const double nominal[4] = {0.0, 1.0, 0.8, 0.0};
    for (int p = 0; p < 4; ++p) {
      EXPECT_TRUE(e.identified[p]) << IdentifiedParameterName(p);
      EXPECT_LT(std::abs(e.mean[p] - nominal[p]), 3 * e.std[p]) << IdentifiedParameterName(p);
      EXPECT_EQ(f.identifier->planned_mask()[p], min_std == 0.0) << IdentifiedParameterName(p);
      if (min_std > 0) {
        EXPECT_EQ(e.planned[p], nominal[p]) << IdentifiedParameterName(p);
      }
    }
  }
  // A 1.5 kg payload lies far outside 3 stds of none: it is planned on, the rest stay nominal.
  SwingFixture f({"identify.enabled=true", "plant.perturb.payload_kg=1.5"});
  f.Run(2.0, 0.3);
  const IdentifyEstimate& e = f.identifier->estimate();
  EXPECT_TRUE(f.identifier->planned_mask()[kPayload]);
  EXPECT_EQ(e.planned[kPayload], e.mean[kPayload]);
  EXPECT_FALSE(f.identifier->planned_mask()[kKp]);
  EXPECT_EQ(e.planned[kKp], 1.0);
}

TEST(ModelIdentifierTest, OnTheNominalPlantTheIdentifiedPlannerIsTheNominalPlanner) {
  // The closed loop, lock step: planning on what was identified from a nominal plant is planning
  // on the nominal model, bit for bit (the planner model is rewritten every 0.1 s with nominal
  // values), so the walk's closed-loop cost is the nominal planner's to the last digit.
  RunConfig nominal = Walk({"run.duration_s=2.0"});
  RunConfig identified = Walk({"run.duration_s=2.0", "identify.enabled=true"});
  const RunSummary a = SyncRunner(nominal).Run(nullptr);
  const RunSummary b = SyncRunner(identified).Run(nullptr);
  ASSERT_TRUE(b.identification.has_value());
  ASSERT_TRUE(a.closed_loop_cost.has_value() && b.closed_loop_cost.has_value());
  EXPECT_GT(*a.closed_loop_cost, 0);
  EXPECT_EQ(*a.closed_loop_cost, *b.closed_loop_cost);
  EXPECT_EQ(a.final_position_error_m, b.final_position_error_m);
}

TEST(ModelIdentifierTest, AnEstimatesErrorsInTheStartStateAreMarginalisedNotFitted) {
  // The swing of a plant with a 1.5 kg payload, seen through smooth root height and tilt errors
  // (SwingFixture::Estimated). Fitted as if the states were true, the contact forces those errors
  // imply are put into the parameters; read as an estimate, each window is marginalised over
  // start-state errors of the estimate's size (identify.estimate_*_std) and the fit stays near
  // the plant's values.
  const std::vector<std::string> sets = {"identify.enabled=true", "plant.perturb.payload_kg=1.5"};
  double payload[2], kp[2], friction[2];
  for (int reads_estimate = 0; reads_estimate < 2; ++reads_estimate) {
    SwingFixture f(sets, reads_estimate == 1);
    f.Feed(f.Estimated(f.Record(4.0, 0.3)));
    const IdentifyEstimate& e = f.identifier->estimate();
    payload[reads_estimate] = e.mean[kPayload];
    kp[reads_estimate] = e.mean[kKp];
    friction[reads_estimate] = e.mean[kFriction];
  }
  // Measured: as if true, payload 1.04 kg (gain 1.002, friction 0.776); as an estimate, 1.551 kg
  // (0.9987, 0.807). The first bound shows the errors matter; the others are about three times
  // the errors measured.
  EXPECT_GT(std::abs(payload[0] - 1.5), 0.3);
  EXPECT_NEAR(payload[1], 1.5, 0.15);
  EXPECT_NEAR(kp[1], 1.0, 0.005);
  EXPECT_NEAR(friction[1], 0.8, 0.025);
}

TEST(ModelIdentifierTest, WhereThePayloadSitsIsFoundAndStaysExactWhereItStartsRight) {
  // A 2 kg payload 0.1 m ahead of and 0.05 m to the right of the trunk's centre.
  const std::vector<std::string> plant = {
      "identify.enabled=true", "identify.payload_offset_xy=true", "plant.perturb.payload_kg=2.0",
      "plant.perturb.payload_offset=[0.1, -0.05, 0.0]"};
  {
    // Started at the plant's values, the model predicts every window exactly: the fit stays.
    std::vector<std::string> o = plant;
    o.insert(o.end(),
             {"identify.payload_range_kg=[2.0, 3.0]", "identify.payload_offset=[0.1, -0.05, 0]"});
    SwingFixture f(o);
    f.Run(1.0, 0.15);
    const IdentifyEstimate& e = f.identifier->estimate();
    EXPECT_NEAR(e.mean[kPayload], 2.0, 1e-9);
    EXPECT_NEAR(e.mean[kPayloadX], 0.1, 1e-9);
    EXPECT_NEAR(e.mean[kPayloadY], -0.05, 1e-9);
  }
  {
    // From the nominal values (no payload, centred), 4 s of the swing (0.3 rad). Measured: 2.070
    // kg at (0.0934, -0.0473) m, std 0.0027 / 0.0016 m. The bounds are about three times those
    // errors, a few percent of the 0.4 m range.
    SwingFixture f(plant);
    f.Run(4.0, 0.3);
    const IdentifyEstimate& e = f.identifier->estimate();
    EXPECT_NEAR(e.mean[kPayload], 2.0, 0.2);
    EXPECT_NEAR(e.mean[kPayloadX], 0.1, 0.02);
    EXPECT_NEAR(e.mean[kPayloadY], -0.05, 0.01);
    EXPECT_TRUE(e.identified[kPayloadX] && e.identified[kPayloadY]);
    EXPECT_EQ(e.planned[kPayloadX], e.mean[kPayloadX]);
  }
  {
    // No payload: where it sits changes nothing, so both stay unidentified at their start.
    SwingFixture f({"identify.enabled=true", "identify.payload_offset_xy=true"});
    f.Run(2.0, 0.3);
    const IdentifyEstimate& e = f.identifier->estimate();
    const double unidentified = e.prior_std[kPayloadX] / std::sqrt(f.config.identify.prior_weight);
    for (int p : {kPayloadX, kPayloadY}) {
      EXPECT_FALSE(e.identified[p]) << IdentifiedParameterName(p);
      EXPECT_DOUBLE_EQ(e.std[p], unidentified);  // the prior's information only
      EXPECT_EQ(e.planned[p], 0.0);
      EXPECT_FALSE(f.identifier->planned_mask()[p]);
    }
  }
  // payload_offset_xy needs the payload estimated.
  EXPECT_THROW(Walk({"identify.payload_offset_xy=true", "identify.payload=false"}), ConfigError);
}

TEST(ModelIdentifierTest, ADelayThatCannotShowIsReportedUnidentifiedNotAsANumber) {
  // The keyframe's targets held: every command is the same, so no delay changes the motion. The
  // delay's sensitivity is exactly zero, its information stays the prior's, and the planner keeps
  // the nominal (no delay).
  SwingFixture f({"identify.enabled=true", "plant.perturb.payload_kg=2.0"});
  f.Run(2.0, 0.0);
  const IdentifyEstimate& e = f.identifier->estimate();
  EXPECT_FALSE(e.identified[kDelay]);
  EXPECT_DOUBLE_EQ(e.std[kDelay], e.prior_std[kDelay] / std::sqrt(f.config.identify.prior_weight));
  EXPECT_EQ(e.mean[kDelay], 0.0);  // never moved from its start
  EXPECT_EQ(e.planned[kDelay], 0.0);
  EXPECT_FALSE(f.identifier->planned_mask()[kDelay]);
}

TEST(ModelIdentifierTest, AWindowAllocatesNothingAndTheThreadCountChangesNoResult) {
  SwingFixture one(
      {"identify.enabled=true", "identify.payload_offset_xy=true", "plant.perturb.payload_kg=1.0"});
  SwingFixture two({"identify.enabled=true", "identify.payload_offset_xy=true",
                    "plant.perturb.payload_kg=1.0", "identify.threads=2"});
  one.Run(0.1, 0.1);  // warm up
  const std::vector<double> stream = one.Record(0.2, 0.1);
  {
    testing::AllocationCounter allocations;
    one.Feed(stream);  // 20 windows, each with 7 parameter writes (mj_setConst) and rollouts
    EXPECT_EQ(allocations.count(), 0);
  }
  two.Run(0.3, 0.1);
  for (int p = 0; p < kIdentifiedParameters; ++p) {
    EXPECT_EQ(one.identifier->estimate().mean[p], two.identifier->estimate().mean[p]);
    EXPECT_EQ(one.identifier->estimate().std[p], two.identifier->estimate().std[p]);
  }
  // The same reading an estimate: six more rollouts per window (the start-state errors).
  const std::vector<std::string> sets = {"identify.enabled=true", "plant.perturb.payload_kg=1.0"};
  SwingFixture est_one(sets, /*reads_estimate=*/true);
  std::vector<std::string> sets_two = sets;
  sets_two.push_back("identify.threads=2");
  SwingFixture est_two(sets_two, /*reads_estimate=*/true);
  est_one.Feed(est_one.Estimated(est_one.Record(0.1, 0.1)));  // warm up
  const std::vector<double> est_stream = est_one.Estimated(est_one.Record(0.2, 0.1));
  {
    testing::AllocationCounter allocations;
    est_one.Feed(est_stream);
    EXPECT_EQ(allocations.count(), 0);
  }
  est_two.Feed(est_two.Estimated(est_two.Record(0.3, 0.1)));
  for (int p = 0; p < kIdentifiedParameters; ++p) {
    EXPECT_EQ(est_one.identifier->estimate().mean[p], est_two.identifier->estimate().mean[p]);
    EXPECT_EQ(est_one.identifier->estimate().std[p], est_two.identifier->estimate().std[p]);
  }
}

TEST(ModelIdentifierTest, TheWalkIdentifiesItsPayloadAndPlansOnIt) {
  // The closed loop, lock step: the 1.5 kg payload within 0.3 kg by 3 s (the log's columns), the
  // summary's final estimate and error, and the walk still reaches its goal.
  RunConfig config = Walk({"identify.enabled=true", "plant.perturb.payload_kg=1.5"});
  const std::string path = ::testing::TempDir() + "/identify_walk_log.csv";
  SyncRunner runner(config);
  RunSummary s;
  {
    RunLog log(path, runner.plant_model(), false, false, LogExtraColumns(config));
    s = runner.Run(&log);
  }
  EXPECT_TRUE(s.success);
  ASSERT_TRUE(s.identification.has_value());
  ASSERT_EQ(s.identification->parameters.size(), 4u);
  const IdentifiedValue& payload = s.identification->parameters[kPayload];
  EXPECT_EQ(payload.name, "payload_kg");
  EXPECT_EQ(payload.truth, 1.5);
  EXPECT_LT(std::abs(payload.error()), 0.3);
  EXPECT_EQ(s.identification->parameters[kFriction].truth, 0.8);  // the Go1 floor's own
  // The log's id_payload_kg at 3 s.
  std::FILE* f = std::fopen(path.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char line[1 << 16];
  ASSERT_TRUE(std::fgets(line, sizeof(line), f));
  std::vector<std::string> header;
  for (char* c = std::strtok(line, ",\n"); c; c = std::strtok(nullptr, ",\n")) header.push_back(c);
  const auto column = std::find(header.begin(), header.end(), "id_payload_kg") - header.begin();
  ASSERT_LT(column, static_cast<long>(header.size()));
  double at3 = NAN;
  while (std::fgets(line, sizeof(line), f)) {
    std::vector<double> row;
    for (char* c = std::strtok(line, ",\n"); c; c = std::strtok(nullptr, ",\n"))
      row.push_back(std::atof(c));
    if (std::abs(row[0] - 3.0) < 1e-6) at3 = row[column];
  }
  std::fclose(f);
  EXPECT_NEAR(at3, 1.5, 0.3);
}

TEST(ModelIdentifierTest, InRealTimeThePlannersModelTakesTheEstimateOnItsThread) {
  // Wall clock: the estimate reaches the planner's own model on the planner's thread (through
  // the triple buffer, before an iteration). A 1.5 kg payload; velocity_noise 0.01 makes even the
  // standing robot's sag identify it (a loaded machine may leave the robot standing), so the
  // verdict does not depend on how fast the planner runs: after 1.5 s the planner model's root
  // carries the payload within 0.3 kg, and the nominal model (the task's) is untouched.
  RunConfig config =
      Walk({"identify.enabled=true", "plant.perturb.payload_kg=1.5", "identify.velocity_noise=0.01",
            "run.duration_s=1.5", "planner.threads=1"});
  ClosedLoop loop(config, LoopSettings{LoopClock::kWallClock});
  const int root = loop.plant().robot().root_body;
  const double nominal = loop.stack().model->body_mass[root];
  const RunSummary s = loop.Run();
  ASSERT_TRUE(s.identification.has_value());
  EXPECT_TRUE(s.identification->parameters[kPayload].identified);
  EXPECT_NEAR(loop.stack().planner->mutable_model()->body_mass[root] - nominal, 1.5, 0.3);
  EXPECT_EQ(loop.stack().model->body_mass[root], nominal);
}

TEST(ModelIdentifierTest, BadSettingsNameTheField) {
  EXPECT_THROW(
      {
        try {
          SyncRunner runner(
              Walk({"identify.enabled=true", "identify.payload=false", "identify.kp_scale=false",
                    "identify.floor_friction=false", "identify.actuation_delay=false"}));
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("no parameter is estimated"), std::string::npos);
          throw;
        }
      },
      ConfigError);
  EXPECT_THROW(
      {
        try {
          Walk({"identify.kp_scale_range=[1.2, 0.8]"});
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("identify.kp_scale_range"), std::string::npos);
          throw;
        }
      },
      ConfigError);
  EXPECT_THROW(
      {
        try {
          SyncRunner runner(Walk({"identify.enabled=true", "planner.robust.models=3"}));
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("identify.plan_on_estimate"), std::string::npos);
          throw;
        }
      },
      ConfigError);
}

}  // namespace
}  // namespace wbmppi
