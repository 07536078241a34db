#pragma once
// The subcommands of `wbmppi`. Each parses nothing itself: main() fills the options.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wbmppi::app {

struct RunOptions {
  std::string config;
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  std::optional<int> threads;
  std::string out;
  bool quiet = false;
  bool realtime = false;
  std::string video;  ///< MP4 to render while running ("" = none)
};
int RunCommand(const RunOptions& options);

/// `wbmppi render RUN_DIR --video FILE.mp4`.
int RenderCommand(const std::string& run_dir, const std::string& video,
                  const std::vector<std::string>& sets);

struct BenchOptions {
  std::string config = "configs/walk.yaml";
  std::vector<std::string> sets;  ///< planner.* overrides from --samples, --horizon, ... and --set
  int iterations = 200;
  bool table = false;
  bool json = false;
  /// RUN_DIR of a run of this config: plan from the states of its log.csv instead of the
  /// keyframe, with the config's whole task program ("" = the keyframe and the first trot phase).
  std::string states;
  int every = 1;  ///< with states: every `every`-th logged state
  /// Instead of the planner: where a step of the planner model goes (step_profile.h), from the
  /// keyframe or the states, horizon steps each, on one thread.
  bool stages = false;
};
int BenchCommand(const BenchOptions& options);

struct EvalOptions {
  std::string config;
  std::vector<std::string> sets;
  int trials = 10;
  std::uint64_t seed0 = 1;
  int jobs = 0;  ///< parallel trial processes; 0 = one per core
  std::string out;
};
int EvalCommand(const EvalOptions& options);

struct SweepOptions {
  std::string sweep;  ///< the sweep file
  int jobs = 0;       ///< parallel runs; 0 = one per core
  std::string out;
  std::string emit;                ///< "parallel" or "slurm": print the job list instead of running
  std::string executor = "local";  ///< "local" (child processes) or "slurm" (one job array)
  std::string slurm_args;          ///< extra sbatch options, whitespace-separated
  double poll_s = 2.0;             ///< with slurm: squeue period, s
};
int SweepCommand(const SweepOptions& options);

struct PlotOptions {
  std::vector<std::string> csvs;  ///< results.csv files, one panel each
  std::string out;                ///< PNG
};
int PlotCommand(const PlotOptions& options);

/// `wbmppi view`: interactive window over a live real-time session.
struct ViewOptions {
  std::string config;
  std::vector<std::string> sets;
  int width = 1280, height = 720;
  /// The window's frame rate cap [frames/s]; 0: 30, or 10 where OpenGL draws in software (xvfb),
  /// which takes the CPU the planner needs and is not held to a display's rate.
  double fps = 0;
  double duration = 0;     ///< close after this many seconds (0 = until closed)
  std::string script;      ///< key events "TIME KEY [shift]" fed through the GUI's key handler
  std::string screenshot;  ///< PPM of the window at the end
  std::string status;      ///< JSON of the session's state at the end
};
int ViewCommand(const ViewOptions& options);

/// `wbmppi control` and `wbmppi sim-robot`.
struct NodeOptions {
  std::string config;
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  std::optional<int> threads;
  std::string url;        ///< bridge.url override
  std::string transport;  ///< bridge.transport override (lcm, dds, ros1)
  std::string profile;    ///< bridge.dds.profile override (unitree_go, unitree_hg)
  std::string out;
  bool quiet = false;
};
int ControlCommand(const NodeOptions& options);
int SimRobotCommand(const NodeOptions& options);
/// `wbmppi send damp|stop|resume`: one operator command to the controller node, over the transport
/// of `options` (config, --set, --transport, --url).
int SendCommand(const NodeOptions& options, const std::string& command);

}  // namespace wbmppi::app
