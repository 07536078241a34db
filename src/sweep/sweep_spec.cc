#include "wbmppi/sweep/sweep_spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"

namespace wbmppi {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const SweepSpec& s, const std::string& field, const std::string& what) {
  throw ConfigError(s.path + ": field '" + field + "': " + what);
}

std::string Scalar(const SweepSpec& s, const YAML::Node& n, const std::string& field) {
  if (!n.IsScalar()) Fail(s, field, "expected a single value");
  return n.Scalar();
}

// A list of key.path=value overrides (absent: none).
std::vector<std::string> Overrides(const SweepSpec& s, const YAML::Node& n,
                                   const std::string& field) {
  std::vector<std::string> out;
  if (!n) return out;
  if (!n.IsSequence()) Fail(s, field, "expected a list of key.path=value");
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(Scalar(s, n[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

// A folder-name-safe rendering of a value.
std::string Safe(const std::string& v) {
  std::string out;
  for (char c : v)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return out;
}

}  // namespace

SweepSpec LoadSweep(const std::string& path) {
  SweepSpec s;
  s.path = path;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": file not found or unreadable");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError(path + ": expected a map with configs, grid, ...");
  static const std::set<std::string> kKeys = {"configs",  "seeds",  "seed0", "set",  "plants",
                                              "variants", "levels", "grid",  "slurm"};
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (!kKeys.count(k))
      Fail(s, k,
           "unknown field (allowed: configs, seeds, seed0, set, plants, variants, levels, grid, "
           "slurm)");
  }
  const fs::path base = fs::absolute(path).parent_path();

  const YAML::Node configs = root["configs"];
  if (!configs || !configs.IsMap() || configs.size() == 0)
    Fail(s, "configs", "required: a map task name -> config file");
  for (const auto& kv : configs) {
    const std::string task = kv.first.as<std::string>();
    std::vector<std::string> task_sets;
    YAML::Node file;
    file.reset(kv.second);  // rebind (operator= would overwrite the tree)
    if (kv.second.IsMap()) {
      for (const auto& e : kv.second) {
        const std::string k = e.first.as<std::string>();
        if (k != "config" && k != "set")
          Fail(s, "configs." + task + "." + k, "unknown field (allowed: config, set)");
      }
      file.reset(kv.second["config"]);
      if (!file) Fail(s, "configs." + task + ".config", "required: the base config file");
      task_sets = Overrides(s, kv.second["set"], "configs." + task + ".set");
    }
    fs::path p = Scalar(s, file, "configs." + task);
    if (p.is_relative()) p = base / p;
    if (!fs::exists(p)) Fail(s, "configs." + task, "file '" + p.string() + "' not found");
    s.configs.emplace_back(task, fs::weakly_canonical(p).string());
    s.config_sets.push_back(task_sets);
  }
  if (root["seeds"]) {
    try {
      s.seeds = root["seeds"].as<int>();
    } catch (const YAML::Exception&) {
      Fail(s, "seeds", "not an integer");
    }
    if (s.seeds < 1 || s.seeds > 100000)
      Fail(s, "seeds", std::to_string(s.seeds) + " outside [1, 100000]");
  }
  if (root["seed0"]) {
    try {
      s.seed0 = root["seed0"].as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      Fail(s, "seed0", "not a non-negative integer");
    }
  }
  s.sets = Overrides(s, root["set"], "set");
  if (const YAML::Node slurm = root["slurm"]) {
    if (!slurm.IsSequence()) Fail(s, "slurm", "expected a list of sbatch options (--time=1:00:00)");
    for (std::size_t i = 0; i < slurm.size(); ++i) {
      const std::string field = "slurm[" + std::to_string(i) + "]";
      const std::string a = Scalar(s, slurm[i], field);
      if (a.rfind("-", 0) != 0)
        Fail(s, field, "'" + a + "' is not an sbatch option (-x or --name=value)");
      if (a.rfind("--array", 0) == 0 || a.rfind("-a", 0) == 0 || a.rfind("--wrap", 0) == 0)
        Fail(s, field, "'" + a + "': the sweep sets the array and the script itself");
      s.slurm.push_back(a);
    }
  }
  if (const YAML::Node plants = root["plants"]) {
    if (!plants.IsSequence() || plants.size() == 0) Fail(s, "plants", "expected a non-empty list");
    s.plants.clear();
    for (std::size_t i = 0; i < plants.size(); ++i) {
      const std::string p = Scalar(s, plants[i], "plants[" + std::to_string(i) + "]");
      if (p != "mujoco" && p != "ode")
        Fail(s, "plants[" + std::to_string(i) + "]",
             "'" + p + "' is not an available plant engine (available: mujoco, ode)");
      s.plants.push_back(p);
    }
  }
  // Named override lists: variants (column `variant`) and levels (column `level`). A level may be
  // an empty list (e.g. `nominal: []`); a variant may not.
  for (const char* field : {"variants", "levels"}) {
    const YAML::Node named = root[field];
    if (!named) continue;
    const std::string f = field;
    if (!named.IsMap() || named.size() == 0)
      Fail(s, f, "expected a map name -> list of key.path=value");
    for (const auto& kv : named) {
      const std::string name = kv.first.as<std::string>();
      std::vector<std::string> sets = Overrides(s, kv.second, f + "." + name);
      if (f == "variants") {
        if (sets.empty()) Fail(s, f + "." + name, "expected a non-empty list of key.path=value");
        s.variants.emplace_back(name, sets);
      } else {
        s.levels.emplace_back(name, sets);
      }
    }
  }
  const YAML::Node grid = root["grid"];
  if (grid && (!grid.IsMap() || grid.size() == 0))
    Fail(s, "grid", "expected a map config key -> list of values");
  if (!grid && s.variants.empty() && s.levels.empty())
    Fail(s, "grid", "required (or variants or levels): a map config key -> list of values");
  if (grid)
    for (const auto& kv : grid) {
      const std::string key = kv.first.as<std::string>();
      if (!kv.second.IsSequence() || kv.second.size() == 0)
        Fail(s, "grid." + key, "expected a non-empty list of values");
      std::vector<std::string> values;
      for (std::size_t i = 0; i < kv.second.size(); ++i) {
        const YAML::Node v = kv.second[i];
        if (v.IsScalar()) {
          values.push_back(v.Scalar());
        } else {
          YAML::Emitter e;
          e << YAML::Flow << v;
          values.push_back(e.c_str());
        }
      }
      s.grid.emplace_back(key, values);
    }
  // Every override on every base config: key paths and ranges checked now.
  for (std::size_t c = 0; c < s.configs.size(); ++c) {
    const auto& [task, config] = s.configs[c];
    std::vector<std::string> common = s.sets;
    common.insert(common.end(), s.config_sets[c].begin(), s.config_sets[c].end());
    try {
      LoadRunConfig(config, common);
      for (const std::string& plant : s.plants) {
        std::vector<std::string> sets = common;
        sets.push_back("plant.engine=" + plant);
        LoadRunConfig(config, sets);
      }
      for (const auto& [name, overrides] : s.variants) {
        std::vector<std::string> sets = common;
        sets.insert(sets.end(), overrides.begin(), overrides.end());
        LoadRunConfig(config, sets);
      }
      for (const auto& [name, overrides] : s.levels) {
        std::vector<std::string> sets = common;
        sets.insert(sets.end(), overrides.begin(), overrides.end());
        LoadRunConfig(config, sets);
      }
      for (const auto& [key, values] : s.grid)
        for (const std::string& v : values) {
          std::vector<std::string> sets = common;
          sets.push_back(key + "=" + v);
          LoadRunConfig(config, sets);
        }
    } catch (const ConfigError& e) {
      throw ConfigError(s.path + ": with configs." + task + ": " + e.what());
    }
  }
  return s;
}

std::vector<SweepRun> ExpandSweep(const SweepSpec& s) {
  std::vector<SweepRun> runs;
  std::vector<std::size_t> index(s.grid.size(), 0);
  // Variants are swept as a leading dimension; without any, one empty variant.
  const std::size_t variants = std::max<std::size_t>(1, s.variants.size());
  const std::size_t levels = std::max<std::size_t>(1, s.levels.size());
  for (std::size_t c = 0; c < s.configs.size(); ++c)
    for (const std::string& plant : s.plants)
      for (std::size_t vl = 0; vl < variants * levels; ++vl) {
        const std::size_t v = vl / levels, l = vl % levels;
        const auto& [task, config] = s.configs[c];
        std::fill(index.begin(), index.end(), 0);
        for (;;) {
          for (int k = 0; k < s.seeds; ++k) {
            SweepRun r;
            r.task = task;
            r.config = config;
            r.plant = plant;
            r.seed = s.seed0 + k;
            r.sets = s.sets;
            r.sets.insert(r.sets.end(), s.config_sets[c].begin(), s.config_sets[c].end());
            r.sets.push_back("plant.engine=" + plant);
            r.id = Safe(task) + "__" + plant;
            if (!s.variants.empty()) {
              const auto& [name, overrides] = s.variants[v];
              r.values.emplace_back("variant", name);
              r.sets.insert(r.sets.end(), overrides.begin(), overrides.end());
              r.id += "__variant=" + Safe(name);
            }
            if (!s.levels.empty()) {
              const auto& [name, overrides] = s.levels[l];
              r.values.emplace_back("level", name);
              r.sets.insert(r.sets.end(), overrides.begin(), overrides.end());
              r.id += "__level=" + Safe(name);
            }
            for (std::size_t g = 0; g < s.grid.size(); ++g) {
              const auto& [key, values] = s.grid[g];
              r.values.emplace_back(key, values[index[g]]);
              r.sets.push_back(key + "=" + values[index[g]]);
              r.id += "__" + Safe(key) + "=" + Safe(values[index[g]]);
            }
            r.id += "__seed=" + std::to_string(r.seed);
            runs.push_back(r);
          }
          // Next grid point (odometer, last key fastest).
          int g = static_cast<int>(s.grid.size()) - 1;
          for (; g >= 0; --g) {
            if (++index[g] < s.grid[g].second.size()) break;
            index[g] = 0;
          }
          if (g < 0) break;
        }
      }
  return runs;
}

std::string DefaultValue(const std::string& config, const std::string& key) {
  YAML::Node cur = YAML::Load(ToYaml(LoadRunConfig(config)));
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = key.find('.', start);
    const std::string part =
        key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const YAML::Node& c = cur;
    if (!c.IsMap() || !c[part]) return "";
    cur.reset(c[part]);  // rebind (operator= would overwrite the tree)
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (cur.IsScalar()) return cur.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << cur;
  return e.c_str();
}

}  // namespace wbmppi
