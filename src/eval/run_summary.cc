#include "wbmppi/eval/run_summary.h"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace wbmppi {

std::string ToJson(const RunSummary& s) {
  nlohmann::ordered_json j;
  j["success"] = s.success;
  j["fell"] = s.fell;
  j["interrupted"] = s.interrupted;
  j["sim_time_s"] = s.sim_time_s;
  j["time_to_goal_s"] = s.time_to_goal_s ? nlohmann::ordered_json(*s.time_to_goal_s) : nullptr;
  j["final_position_error_m"] = s.final_position_error_m;
  j["min_trunk_height_m"] = s.min_root_height_m;
  j["planning_ms_mean"] = s.planning_ms_mean;
  j["planning_ms_p99"] = s.planning_ms_p99;
  j["iterations"] = s.iterations;
  j["threads"] = s.threads;
  j["rollouts_per_step"] = s.rollouts_per_step;
  j["phases_reached"] = s.phases_reached;
  j["phases_total"] = s.phases_total;
  j["seed"] = s.seed;
  j["mode"] = s.realtime ? "realtime" : "synchronous";
  j["waypoints_reached"] = s.waypoints_reached;
  j["waypoints_total"] = s.waypoints_total;
  j["max_height_m"] = s.max_height_m;
  if (s.reached_top) j["reached_top"] = *s.reached_top;
  if (s.box_min_error_m) j["box_min_error_m"] = *s.box_min_error_m;
  if (s.box_final_error_m) j["box_final_error_m"] = *s.box_final_error_m;
  if (s.closed_loop_cost) j["closed_loop_cost"] = *s.closed_loop_cost;
  if (!s.predicates.empty()) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const PredicateValue& v : s.predicates)
      list.push_back({{"name", v.name}, {"value", v.value}, {"measure", v.measure}});
    j["predicates"] = list;
  }
  j["plant_warnings"] = s.plant_warnings;
  if (!s.plant_warning.empty()) j["plant_warning"] = s.plant_warning;
  if (s.estimation) {
    const EstimationStats& e = *s.estimation;
    j["estimation"] = {{"position_rms_m", e.position_rms_m},
                       {"attitude_rms_deg", e.attitude_rms_deg},
                       {"linear_velocity_rms_mps", e.linear_velocity_rms_mps},
                       {"angular_velocity_rms_radps", e.angular_velocity_rms_radps},
                       {"joint_velocity_rms_radps", e.joint_velocity_rms_radps},
                       {"position_max_m", e.position_max_m},
                       {"rejected_measurements", e.rejected_measurements}};
    if (e.has_object)
      j["estimation"]["object"] = {
          {"position_rms_m", e.object_position_rms_m},
          {"velocity_rms_mps", e.object_velocity_rms_mps},
          {"angular_velocity_rms_radps", e.object_angular_velocity_rms_radps}};
  }
  if (s.identification) {
    const IdentificationStats& id = *s.identification;
    nlohmann::ordered_json params = nlohmann::ordered_json::object();
    for (const IdentifiedValue& v : id.parameters)
      params[v.name] = {
          {"identified", v.identified}, {"estimate", v.estimate}, {"std", v.std},
          {"prior_std", v.prior_std},   {"truth", v.truth},       {"error", v.error()}};
    j["identification"] = {
        {"parameters", params}, {"windows", id.windows}, {"step_ms_mean", id.step_ms_mean}};
  }
  if (s.realtime) {
    j["achieved_rate_hz"] = s.realtime->achieved_rate_hz;
    j["latency_ms_p50"] = s.realtime->latency_ms_p50;
    j["latency_ms_p99"] = s.realtime->latency_ms_p99;
    j["overruns"] = s.realtime->overruns;
    j["control_steps"] = s.realtime->control_steps;
    j["stale_plan_steps"] = s.realtime->stale_plan_steps;
    j["stale_plan_fraction"] = s.realtime->stale_plan_fraction();
    j["realtime_factor"] = s.realtime->realtime_factor;
    j["cut_iterations"] = s.realtime->cut_iterations;
    j["samples_not_run"] = s.realtime->samples_not_run;
    j["samples_planned"] = s.realtime->samples_planned;
    j["samples_not_run_fraction"] = s.realtime->samples_not_run_fraction();
  }
  return j.dump(2) + "\n";
}

std::string ToText(const RunSummary& s) {
  char buf[512];
  char ttg[32] = "never";
  if (s.time_to_goal_s) std::snprintf(ttg, sizeof(ttg), "%.2f s", *s.time_to_goal_s);
  std::snprintf(buf, sizeof(buf),
                "%s%s%s\n  goal reached (within radius): %s   final error %.3f m   phases %d/%d\n"
                "  sim time %.2f s, %ld iterations, planning %.2f ms mean / %.2f ms p99 on %d "
                "thread(s), seed %llu\n",
                s.success ? "SUCCESS" : "FAILURE", s.fell ? " (fell)" : "",
                s.interrupted ? " (interrupted)" : "", ttg, s.final_position_error_m,
                s.phases_reached, s.phases_total, s.sim_time_s, s.iterations, s.planning_ms_mean,
                s.planning_ms_p99, s.threads, static_cast<unsigned long long>(s.seed));
  std::string text = buf;
  if (s.plant_warnings > 0)
    text += "  plant: " + std::to_string(s.plant_warnings) +
            " MuJoCo warning(s), the first: " + s.plant_warning + "\n";
  std::snprintf(buf, sizeof(buf), "  waypoints %d/%d   max root height %.3f m", s.waypoints_reached,
                s.waypoints_total, s.max_height_m);
  text += buf;
  if (s.reached_top) text += *s.reached_top ? "   top reached" : "   top NOT reached";
  if (s.box_min_error_m) {
    std::snprintf(buf, sizeof(buf), "   box error %.3f m min / %.3f m final", *s.box_min_error_m,
                  *s.box_final_error_m);
    text += buf;
  }
  text += "\n";
  for (const PredicateValue& v : s.predicates) {
    std::snprintf(buf, sizeof(buf), "  %s %s (%.3f)\n", v.value ? "met    " : "NOT met",
                  v.name.c_str(), v.measure);
    text += buf;
  }
  if (s.estimation) {
    std::snprintf(
        buf, sizeof(buf),
        "  estimation RMS: position %.4f m, attitude %.3f deg, velocity %.3f m/s, angular "
        "%.3f rad/s, joints %.3f rad/s; %ld rejected\n",
        s.estimation->position_rms_m, s.estimation->attitude_rms_deg,
        s.estimation->linear_velocity_rms_mps, s.estimation->angular_velocity_rms_radps,
        s.estimation->joint_velocity_rms_radps, s.estimation->rejected_measurements);
    text += buf;
    if (s.estimation->has_object) {
      std::snprintf(buf, sizeof(buf),
                    "  object estimation RMS: position %.4f m, velocity %.3f m/s, angular %.3f "
                    "rad/s\n",
                    s.estimation->object_position_rms_m, s.estimation->object_velocity_rms_mps,
                    s.estimation->object_angular_velocity_rms_radps);
      text += buf;
    }
  }
  if (s.identification) {
    text += "  identified:";
    for (const IdentifiedValue& v : s.identification->parameters) {
      if (v.identified)
        std::snprintf(buf, sizeof(buf), " %s %.4g +- %.2g (plant %.4g);", v.name.c_str(),
                      v.estimate, v.std, v.truth);
      else
        std::snprintf(buf, sizeof(buf), " %s not revealed by the motion (plant %.4g);",
                      v.name.c_str(), v.truth);
      text += buf;
    }
    text += "\n";
  }
  if (s.realtime) {
    std::snprintf(
        buf, sizeof(buf),
        "  real time: %.1f Hz achieved, latency %.1f ms p50 / %.1f ms p99, %ld overruns, "
        "realtime factor %.3f\n  stale plans: %.1f %% of control steps (%ld / %ld) had no "
        "new plan since the step before\n",
        s.realtime->achieved_rate_hz, s.realtime->latency_ms_p50, s.realtime->latency_ms_p99,
        s.realtime->overruns, s.realtime->realtime_factor,
        100.0 * s.realtime->stale_plan_fraction(), s.realtime->stale_plan_steps,
        s.realtime->control_steps);
    text += buf;
    if (s.realtime->samples_not_run > 0) {
      std::snprintf(buf, sizeof(buf),
                    "  time budget: %ld iterations cut, %.1f %% of samples not run (%ld / %ld)\n",
                    s.realtime->cut_iterations, 100.0 * s.realtime->samples_not_run_fraction(),
                    s.realtime->samples_not_run, s.realtime->samples_planned);
      text += buf;
    }
  }
  return text;
}

}  // namespace wbmppi
