// The `wbmppi` command: parses arguments and calls a subcommand (apps/*_command.cc).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"
#include "data_dir.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"
#include "wbmppi/plant/mujoco_model.h"

int main(int argc, char** argv) {
  using namespace wbmppi::app;
  CLI::App app{"wbmppi: whole-body MPPI for legged robots on MuJoCo"};
  app.require_subcommand(1);

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "run a task in closed loop (synchronous mode)");
  run_cmd->add_option("config", run.config, "task config (YAML)")->required();
  run_cmd->add_option("--set", run.sets, "override a field: key.path=value (repeatable)");
  run_cmd->add_option("--seed", run.seed, "planner seed (planner.seed)");
  run_cmd->add_option("--duration", run.duration, "simulated seconds (run.duration_s)");
  run_cmd->add_option("--threads", run.threads, "rollout threads (planner.threads), 0 = all cores");
  run_cmd->add_option("--out", run.out, "output folder (default runs/<config>-<time>)");
  run_cmd->add_flag("--quiet", run.quiet, "no progress line");
  run_cmd->add_flag("--realtime", run.realtime, "real-time mode (run.realtime)");
  run_cmd->add_option("--video", run.video, "also render an MP4 (own thread; video.* settings)");

  std::string render_dir, render_video;
  std::vector<std::string> render_sets;
  CLI::App* render_cmd =
      app.add_subcommand("render", "render a finished run (config.yaml + log.csv) to MP4");
  render_cmd->add_option("run_dir", render_dir, "run folder")->required();
  render_cmd->add_option("--video", render_video, "MP4 to write")->required();
  render_cmd->add_option("--set", render_sets, "override a field (e.g. video.width=1280)");

  BenchOptions bench;
  std::optional<int> samples, horizon, knots, threads;
  std::optional<std::string> interpolation;
  CLI::App* bench_cmd =
      app.add_subcommand("bench", "planner rate and efficiency vs raw mj_step throughput");
  bench_cmd->add_option("--config", bench.config, "config whose planner model and task to use");
  bench_cmd->add_option("--samples,-N", samples, "samples N");
  bench_cmd->add_option("--horizon,-T", horizon, "horizon T");
  bench_cmd->add_option("--knots,-K", knots, "spline knots K");
  bench_cmd->add_option("--interpolation", interpolation, "direct | zero | linear | cubic");
  bench_cmd->add_option("--threads", threads, "rollout threads (0 = all cores)");
  bench_cmd->add_option("--set", bench.sets, "override a config field: key.path=value");
  bench_cmd->add_option("--iterations", bench.iterations, "measured iterations per configuration");
  bench_cmd->add_flag("--table", bench.table,
                      "N in {10, 30, 100} x T in {20, 40, 80} x threads {1, 2}");
  bench_cmd->add_flag("--json", bench.json, "one JSON object per configuration");
  bench_cmd->add_option("--states", bench.states,
                        "RUN_DIR of a run of this config: plan once from each state of its log "
                        "(in order, the whole task) instead of the keyframe");
  bench_cmd->add_option("--every", bench.every, "with --states: every K-th logged state");
  bench_cmd->add_flag("--stages", bench.stages,
                      "where one mj_step of the planner model goes: MuJoCo's stage timers over "
                      "rollouts of the horizon from the keyframe or --states, one thread");

  EvalOptions eval;
  CLI::App* eval_cmd = app.add_subcommand("eval", "K seeded trials in parallel processes");
  eval_cmd->add_option("config", eval.config, "task config (YAML)")->required();
  eval_cmd->add_option("--trials", eval.trials, "number of trials K")->check(CLI::Range(1, 100000));
  eval_cmd->add_option("--seed0", eval.seed0, "first seed (trials use seed0 .. seed0+K-1)");
  eval_cmd->add_option("--jobs", eval.jobs, "parallel processes (0 = one per core)")
      ->check(CLI::Range(0, 1024));
  eval_cmd->add_option("--set", eval.sets, "override a field in every trial: key.path=value");
  eval_cmd->add_option("--out", eval.out, "output folder (default runs/<config>-eval)");

  NodeOptions control, robot;
  CLI::App* control_cmd = app.add_subcommand(
      "control",
      "controller node: robot state in (LCM or DDS) -> estimator, MPPI, safety -> PD targets out");
  CLI::App* robot_cmd = app.add_subcommand(
      "sim-robot",
      "robot node backed by the plant: the Go1 LCM driver's messages or Unitree's DDS ones");
  for (auto [cmd, o] : {std::pair{control_cmd, &control}, std::pair{robot_cmd, &robot}}) {
    cmd->add_option("config", o->config, "task config (YAML)")->required();
    cmd->add_option("--set", o->sets, "override a field: key.path=value (repeatable)");
    cmd->add_option("--seed", o->seed, "planner seed (planner.seed)");
    cmd->add_option("--duration", o->duration, "plant seconds to run (run.duration_s)");
    cmd->add_option("--threads", o->threads, "rollout threads (planner.threads)");
    cmd->add_option("--url", o->url, "LCM URL (bridge.url)");
    cmd->add_option("--transport", o->transport, "lcm | dds | ros1 (bridge.transport)");
    cmd->add_option("--profile", o->profile,
                    "DDS robot profile: unitree_go | unitree_hg (bridge.dds.profile)");
    cmd->add_option("--out", o->out, "output folder");
    cmd->add_flag("--quiet", o->quiet, "no progress line");
  }

  SweepOptions sweep;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep", "config overrides x seeds as parallel, resumable runs; one CSV row per run");
  sweep_cmd->add_option("sweep", sweep.sweep, "sweep file (YAML, see sweeps/)")->required();
  sweep_cmd->add_option("--jobs", sweep.jobs, "parallel runs (0 = one per core)")
      ->check(CLI::Range(0, 4096));
  sweep_cmd->add_option("--out", sweep.out, "output folder (default runs/sweep-<name>)");
  sweep_cmd->add_option("--emit", sweep.emit,
                        "print the unfinished runs as a job list instead: parallel | slurm");
  sweep_cmd
      ->add_option("--executor", sweep.executor,
                   "where the runs run: local (child processes) | slurm (one job array, watched "
                   "until done)")
      ->check(CLI::IsMember({"local", "slurm"}));
  sweep_cmd->add_option("--slurm-args", sweep.slurm_args,
                        "extra sbatch options, e.g. \"--partition=cpu --time=00:30:00\" (after "
                        "the sweep file's slurm list)");
  sweep_cmd->add_option("--poll", sweep.poll_s, "with --executor slurm: squeue period, s")
      ->check(CLI::Range(0.1, 600.0));

  PlotOptions plot;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot", "figures of sweep results: Fig. 5 bars (interpolation), Fig. 6 curves (others)");
  plot_cmd->add_option("csv", plot.csvs, "results.csv files, one panel each")->required();
  plot_cmd->add_option("--out", plot.out, "PNG to write")->required();

  ViewOptions view;
  CLI::App* view_cmd = app.add_subcommand(
      "view", "interactive window: the task in real time, goal, phases and tuning live");
  view_cmd->add_option("config", view.config, "task config (YAML)")->required();
  view_cmd->add_option("--set", view.sets, "override a field: key.path=value (repeatable)");
  view_cmd->add_option("--width", view.width, "window width [px]");
  view_cmd->add_option("--height", view.height, "window height [px]");
  view_cmd
      ->add_option("--fps", view.fps,
                   "frame rate cap [frames/s]; 0: 30, or 10 on a software renderer")
      ->check(CLI::Range(0.0, 240.0));
  view_cmd->add_option("--duration", view.duration, "close after this many seconds");
  view_cmd->add_option("--script", view.script, "key events: lines 'TIME KEY [shift]'");
  view_cmd->add_option("--screenshot", view.screenshot, "PPM of the window at the end");
  view_cmd->add_option("--status", view.status, "JSON of the session state at the end");

  std::string send_what;
  NodeOptions send;
  CLI::App* send_cmd =
      app.add_subcommand("send", "operator command to the controller node: damp | stop | resume");
  send_cmd->add_option("command", send_what, "damp (latched), stop (damp and exit), resume")
      ->required();
  send_cmd->add_option("--config", send.config, "the controller's config (its bridge section)");
  send_cmd->add_option("--set", send.sets, "override a config field (with --config)");
  send_cmd->add_option("--transport", send.transport, "lcm | dds | ros1 (bridge.transport)");
  send_cmd->add_option("--url", send.url, "LCM URL (default bridge.url's default)");

  CLI11_PARSE(app, argc, argv);
  for (std::string* path : {&run.config, &eval.config, &bench.config, &sweep.sweep, &view.config,
                            &control.config, &robot.config, &send.config})
    ResolveDataPath(path);
  wbmppi::QuietMujocoWarnings();  // the plant reports its own warnings (summary.json)
  try {
    if (run_cmd->parsed()) return RunCommand(run);
    if (render_cmd->parsed()) return RenderCommand(render_dir, render_video, render_sets);
    if (eval_cmd->parsed()) return EvalCommand(eval);
    if (control_cmd->parsed()) return ControlCommand(control);
    if (robot_cmd->parsed()) return SimRobotCommand(robot);
    if (sweep_cmd->parsed()) return SweepCommand(sweep);
    if (view_cmd->parsed()) return ViewCommand(view);
    if (plot_cmd->parsed()) return PlotCommand(plot);
    if (send_cmd->parsed()) return SendCommand(send, send_what);
    if (bench_cmd->parsed()) {
      if (samples) bench.sets.push_back("planner.samples=" + std::to_string(*samples));
      if (horizon) bench.sets.push_back("planner.horizon=" + std::to_string(*horizon));
      if (knots) bench.sets.push_back("planner.knots=" + std::to_string(*knots));
      if (interpolation) bench.sets.push_back("planner.interpolation=" + *interpolation);
      if (threads) bench.sets.push_back("planner.threads=" + std::to_string(*threads));
      if (bench.iterations < 1) throw wbmppi::ConfigError("--iterations must be at least 1");
      if (bench.every < 1) throw wbmppi::ConfigError("--every must be at least 1");
      return BenchCommand(bench);
    }
  } catch (const wbmppi::ConfigError& e) {  // bad config or model input
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const wbmppi::IoError& e) {  // a file, folder, process or transport failed
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {  // an internal failure (a bug): report it, never abort
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
