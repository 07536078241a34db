#pragma once
/// @file
/// A parameter sweep: base configs x plant engines x a grid of config overrides x seeds (README,
/// "Ablation sweeps").

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace wbmppi {

/// A sweep file (YAML; examples in sweeps/): `configs` maps task names to base configs (relative to
/// the sweep file), each either a path or {config: path, set: [overrides of this task only]};
/// `seeds` and `seed0` give the seeds seed0 .. seed0 + seeds - 1, `set` lists overrides applied to
/// every run, `plants` the plant engines (plant.engine), `variants` maps names to override lists
/// (swept as one column `variant`, e.g. planners at equal rollout budgets), `levels` likewise
/// (column `level`, e.g. plant perturbations; a level's list may be empty), and `grid` maps config
/// key paths to value lists. The product of variants, levels and grid values is swept; at least
/// one of the three is required. `slurm` lists sbatch options for `wbmppi sweep --executor slurm`
/// (e.g. `[--partition=cpu, --time=00:30:00]`), never --array (the sweep sets it).
struct SweepSpec {
  std::string path;                                          ///< the sweep file
  std::vector<std::pair<std::string, std::string>> configs;  ///< (task, absolute config path)
  std::vector<std::vector<std::string>> config_sets;         ///< per task (configs order)
  int seeds = 10;
  std::uint64_t seed0 = 1;
  std::vector<std::string> sets;
  std::vector<std::string> plants = {"mujoco"};
  std::vector<std::pair<std::string, std::vector<std::string>>> variants;  ///< (name, overrides)
  std::vector<std::pair<std::string, std::vector<std::string>>> levels;    ///< (name, overrides)
  std::vector<std::pair<std::string, std::vector<std::string>>> grid;      ///< (key, values)
  std::vector<std::string> slurm;  ///< sbatch options of --executor slurm
};

/// One run of a sweep.
struct SweepRun {
  std::string task, config, plant;
  /// (key, value): ("variant", name) first if the sweep has variants, ("level", name) if it has
  /// levels, then the grid's keys in order
  std::vector<std::pair<std::string, std::string>> values;
  std::uint64_t seed = 0;
  std::string id;                 ///< unique folder name, stable across reruns
  std::vector<std::string> sets;  ///< every override of this run (spec sets + values + plant)
};

/// Loads and validates a sweep file: unknown keys, empty lists, bad seeds and every grid value
/// (each is loaded into each base config, so key paths and ranges are checked before anything
/// runs). Throws ConfigError naming the file and the field.
SweepSpec LoadSweep(const std::string& path);

/// The runs in a fixed order: task, plant, variant, level, grid values (last key fastest), seed.
std::vector<SweepRun> ExpandSweep(const SweepSpec& spec);

/// The base config's resolved value of `key` (e.g. "planner.rate_hz") as YAML text.
std::string DefaultValue(const std::string& config, const std::string& key);

}  // namespace wbmppi
