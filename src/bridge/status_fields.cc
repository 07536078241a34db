#include "status_fields.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace wbmppi {
namespace {

constexpr const char* kGoalKeys[2] = {"final_goal_x", "final_goal_y"};

}  // namespace

std::vector<std::pair<std::string, std::string>> StatusFields(const ControllerStatus& s) {
  std::vector<std::pair<std::string, std::string>> f = {
      {"mode", std::to_string(s.mode)},
      {"planning_rate_hz", std::to_string(s.planning_rate_hz)},
      {"iterations", std::to_string(s.iterations)},
      {"overruns", std::to_string(s.overruns)},
      {"rejected", std::to_string(s.rejected)},
      {"phase", std::to_string(s.phase)},
      {"phases_completed", std::to_string(s.phases_completed)},
      {"last_error", s.last_error},
      {"timestamp_us", std::to_string(s.timestamp_us)}};
  if (s.has_goal) {
    for (int k = 0; k < 2; ++k) {
      char text[32];
      std::snprintf(text, sizeof(text), "%.6f", s.final_goal[k]);
      f.emplace_back(kGoalKeys[k], text);
    }
  }
  return f;
}

void StatusFieldReader::Field(const std::string& key, const char* v) {
  ControllerStatus* s = s_;
  if (key == "mode") s->mode = std::atoi(v);
  if (key == "planning_rate_hz") s->planning_rate_hz = std::atof(v);
  if (key == "iterations") s->iterations = std::atoll(v);
  if (key == "overruns") s->overruns = std::atoll(v);
  if (key == "rejected") s->rejected = std::atoll(v);
  if (key == "phase") s->phase = std::atoi(v);
  if (key == "phases_completed") s->phases_completed = std::atoi(v);
  if (key == "last_error") s->last_error = v;
  if (key == "timestamp_us") s->timestamp_us = std::atoll(v);
  for (int k = 0; k < 2; ++k)
    if (key == kGoalKeys[k]) {
      char* end = nullptr;
      const double x = std::strtod(v, &end);
      if (end == v || *end != '\0' || !std::isfinite(x)) continue;
      s->final_goal[k] = x;
      goal_fields_ |= 1u << k;
    }
}

void StatusFieldReader::Finish() { s_->has_goal = goal_fields_ == 0x3u; }

}  // namespace wbmppi
