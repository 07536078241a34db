// Python bindings (Debian's pybind11 and NumPy): configs, the planner, runs and evaluations. Thin:
// every call goes to the C++ API; config and model errors become wbmppi.ConfigError (a
// ValueError) and I/O errors wbmppi.IoError (an OSError), with the C++ messages.
#include <mujoco/mujoco.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/run_log.h"
#include "wbmppi/eval/run_summary.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/loop/sync_runner.h"
#include "wbmppi/plant/mujoco_model.h"

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

namespace wbmppi {
namespace {

py::object Json(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

const double* Checked(const Array& a, int n, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw ConfigError(std::string(what) + ": expected a 1-D array of " + std::to_string(n) +
                      " values, got " + std::to_string(a.size()));
  return a.data();
}

// A plan copied out of the planner (valid after the planner's next iteration).
struct PyPlan {
  Plan plan;
  Array Evaluate(double t) const {
    Array u(plan.nu());
    plan.Evaluate(t, u.mutable_data());
    return u;
  }
  Array Knots() const {
    Array k({plan.knots(), plan.nu()});
    std::copy(plan.knot_values(), plan.knot_values() + plan.knots() * plan.nu(), k.mutable_data());
    return k;
  }
};

// The planner side of a config: planner model, task program, planner.
class PyPlanner {
 public:
  explicit PyPlanner(const RunConfig& config)
      : config_(config), stack_(BuildPlanningStack(config)), data_(mj_makeData(model())) {
    const int key = KeyframeId(model(), config.model.keyframe, "planner");
    mj_resetDataKeyframe(model(), data_.get(), key);
    mj_forward(model(), data_.get());
    stack_.planner->ResetPlan(data_->ctrl, data_->time);
  }
  const mjModel* model() const { return stack_.model.get(); }

  py::tuple InitialState() const {
    Array q(model()->nq), v(model()->nv);
    std::copy(data_->qpos, data_->qpos + model()->nq, q.mutable_data());
    std::copy(data_->qvel, data_->qvel + model()->nv, v.mutable_data());
    return py::make_tuple(q, v, data_->time);
  }
  void Reset(const Array& u, double t) {
    stack_.planner->ResetPlan(Checked(u, model()->nu, "reset: u"), t);
  }
  PyPlan Iterate(const Array& qpos, const Array& qvel, double t) {
    const double* q = Checked(qpos, model()->nq, "iterate: qpos");
    const double* v = Checked(qvel, model()->nv, "iterate: qvel");
    {
      py::gil_scoped_release release;  // planning runs on the pool, without Python
      stack_.task->Observe(q, t);
      stack_.planner->Iterate(q, v, t);
    }
    PyPlan p{stack_.planner->plan()};
    return p;
  }
  void SetLambda(double lambda) {
    if (!stack_.planner->SetTemperature(lambda))
      throw ConfigError("lambda = " + std::to_string(lambda) +
                        ": must be positive and finite, for a planner with a temperature");
  }
  void ScaleSigma(double factor) {
    if (!stack_.planner->ScaleNoise(factor))
      throw ConfigError("sigma factor = " + std::to_string(factor) +
                        ": must be positive and finite");
  }
  void SetWeight(const std::string& term, double w) {
    const std::vector<std::string> names = stack_.task->cost_term_names();
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == term) {
        if (!stack_.task->SetCostWeight(static_cast<int>(i), w))
          throw ConfigError("weight of '" + term + "' = " + std::to_string(w) +
                            ": must be non-negative and finite");
        return;
      }
    throw ConfigError("no cost term '" + term + "' in this task");
  }
  py::dict Weights() const {
    py::dict d;
    const std::vector<std::string> names = stack_.task->cost_term_names();
    for (std::size_t i = 0; i < names.size(); ++i)
      d[py::str(names[i])] = stack_.task->cost_weight(static_cast<int>(i));
    return d;
  }
  Planner& planner() { return *stack_.planner; }
  const std::array<double, 3> Goal(const Array& qpos) const {
    return stack_.task->Goal(Checked(qpos, model()->nq, "goal: qpos"));
  }

 private:
  RunConfig config_;
  PlanningStack stack_;
  DataPtr data_;
};

// One synchronous run; with `out`, writes config.yaml, log.csv and summary.json there.
py::object Run(const RunConfig& config, const std::string& out) {
  std::string summary;
  {
    py::gil_scoped_release release;
    SyncRunner runner(config);
    std::unique_ptr<RunLog> log;
    if (!out.empty()) {
      std::filesystem::create_directories(out);
      std::ofstream(std::filesystem::path(out) / "config.yaml") << ToYaml(config);
      log = std::make_unique<RunLog>((std::filesystem::path(out) / "log.csv").string(),
                                     runner.plant_model(), config.estimator.enabled,
                                     config.plant.perturb.actuation_delay_s > 0,
                                     LogExtraColumns(config));
    }
    summary = ToJson(runner.Run(log.get()));
    if (!out.empty()) std::ofstream(std::filesystem::path(out) / "summary.json") << summary;
  }
  return Json(summary);
}

}  // namespace
}  // namespace wbmppi

PYBIND11_MODULE(wbmppi, m) {
  using namespace wbmppi;
  m.doc() = "wbmppi: whole-body MPPI for legged robots on MuJoCo (C++ bindings)";
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<IoError> io_error(m, "IoError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const IoError& e) {
      io_error(e.what());
    }
  });

  py::class_<RunConfig>(m, "Config", "a resolved run config (load_config)")
      .def(
          "to_yaml", [](const RunConfig& c) { return ToYaml(c); }, "the resolved config as YAML")
      .def_property_readonly("seed", [](const RunConfig& c) { return c.planner.seed; });
  m.def("load_config", &LoadRunConfig, py::arg("path"),
        py::arg("overrides") = std::vector<std::string>{},
        "Loads and validates a YAML config with key.path=value overrides; raises ConfigError.");

  py::class_<PyPlan>(m, "Plan", "a plan: knots at absolute times, interpolated between")
      .def("evaluate", &PyPlan::Evaluate, py::arg("t"), "controls (nu,) at time t [s]")
      .def_property_readonly("knots", &PyPlan::Knots, "knot values (K, nu)")
      .def_property_readonly("start_time", [](const PyPlan& p) { return p.plan.start_time(); });

  py::class_<PyPlanner>(m, "Planner", "the config's planner, task and planner model")
      .def(py::init<const RunConfig&>(), py::arg("config"))
      .def("initial_state", &PyPlanner::InitialState, "(qpos, qvel, time) of model.keyframe")
      .def("reset", &PyPlanner::Reset, py::arg("u"), py::arg("t"), "every knot to u at time t")
      .def("iterate", &PyPlanner::Iterate, py::arg("qpos"), py::arg("qvel"), py::arg("t"),
           "one planning iteration from a state at time t [s] (GIL released); returns the plan")
      .def("goal", &PyPlanner::Goal, py::arg("qpos"), "the current goal position [m]")
      .def_property(
          "lambda_", [](PyPlanner& p) { return p.planner().temperature(); }, &PyPlanner::SetLambda,
          "temperature (live; ConfigError if not positive)")
      .def("scale_sigma", &PyPlanner::ScaleSigma, py::arg("factor"))
      .def_property_readonly("sigma", [](PyPlanner& p) { return p.planner().noise_scale(); })
      .def("set_weight", &PyPlanner::SetWeight, py::arg("term"), py::arg("weight"))
      .def_property_readonly("weights", &PyPlanner::Weights)
      .def_property_readonly("nominal_cost",
                             [](PyPlanner& p) { return p.planner().nominal_cost(); })
      .def_property_readonly("best_cost", [](PyPlanner& p) { return p.planner().best_cost(); })
      .def_property_readonly("rollouts_per_iteration",
                             [](PyPlanner& p) { return p.planner().rollouts_per_iteration(); })
      .def_property_readonly("nq", [](PyPlanner& p) { return p.model()->nq; })
      .def_property_readonly("nv", [](PyPlanner& p) { return p.model()->nv; })
      .def_property_readonly("nu", [](PyPlanner& p) { return p.model()->nu; });

  m.def("run", &Run, py::arg("config"), py::arg("out") = std::string(),
        "One synchronous run (GIL released); returns summary.json as a dict. With out, writes "
        "config.yaml, log.csv and summary.json there.");
  m.def(
      "evaluate",
      [](const RunConfig& config, int trials, std::uint64_t seed0) {
        if (trials < 1) throw ConfigError("evaluate: trials must be at least 1");
        py::list runs;
        int successes = 0;
        for (int k = 0; k < trials; ++k) {
          RunConfig c = config;
          c.planner.seed = seed0 + k;
          py::object s = Run(c, "");
          successes += s["success"].cast<bool>();
          runs.append(s);
        }
        py::dict out;
        out["trials"] = trials;
        out["successes"] = successes;
        out["success_rate"] = static_cast<double>(successes) / trials;
        out["per_trial"] = runs;
        return out;
      },
      py::arg("config"), py::arg("trials"), py::arg("seed0") = 1,
      "Seeded trials (seeds seed0 .. seed0 + trials - 1), one after another; returns "
      "{trials, successes, success_rate, per_trial: [summary dicts]}.");
  m.def(
      "sweep_rows",
      [](const std::string& csv) {
        py::object f = py::module_::import("builtins").attr("open")(csv);
        py::list rows(py::module_::import("csv").attr("DictReader")(f));
        f.attr("close")();
        return rows;
      },
      py::arg("results_csv"), "rows of a sweep's results.csv as dicts");
}
