#include "wbmppi/eval/run_log.h"

#include <cmath>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"

namespace wbmppi {

namespace {

// Column names of a joint's qpos (or qvel when `velocity`) entries.
std::vector<std::string> JointColumns(const mjModel* m, bool velocity) {
  std::vector<std::string> cols;
  static const char* kFreePos[] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  static const char* kFreeVel[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  static const char* kBallPos[] = {"qw", "qx", "qy", "qz"};
  static const char* kBallVel[] = {"wx", "wy", "wz"};
  for (int j = 0; j < m->njnt; ++j) {
    const char* n = mj_id2name(m, mjOBJ_JOINT, j);
    const std::string name = n ? n : "joint" + std::to_string(j);
    const std::string prefix = velocity ? "qd_" : "q_";
    switch (m->jnt_type[j]) {
      case mjJNT_FREE:
        for (int i = 0; i < (velocity ? 6 : 7); ++i)
          cols.push_back(name + "_" + (velocity ? kFreeVel[i] : kFreePos[i]));
        break;
      case mjJNT_BALL:
        for (int i = 0; i < (velocity ? 3 : 4); ++i)
          cols.push_back(name + "_" + (velocity ? kBallVel[i] : kBallPos[i]));
        break;
      default:
        cols.push_back(prefix + name);
    }
  }
  return cols;
}

}  // namespace

std::vector<std::string> LogStateColumns(const mjModel* m) {
  std::vector<std::string> cols = JointColumns(m, false);
  for (auto& c : JointColumns(m, true)) cols.push_back(std::move(c));
  for (int i = 0; i < m->nu; ++i) {
    const char* n = mj_id2name(m, mjOBJ_ACTUATOR, i);
    cols.push_back(std::string("u_") + (n ? n : std::to_string(i).c_str()));
  }
  return cols;
}

RunLog::RunLog(const std::string& path, const mjModel* m, bool estimate, bool applied,
               std::vector<std::string> extra)
    : nq_(m->nq),
      nv_(m->nv),
      nu_(m->nu),
      estimate_(estimate),
      applied_(applied),
      extra_(static_cast<int>(extra.size())) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw IoError("cannot open log file '" + path + "' for writing");
  header_ = "time,phase,goal_x,goal_y,goal_z";
  for (const auto& c : LogStateColumns(m)) header_ += "," + c;
  header_ += ",cost_nominal,cost_best,planning_ms";
  if (estimate_) header_ += ",est_x,est_y,est_z,est_qw,est_qx,est_qy,est_qz,est_vx,est_vy,est_vz";
  if (applied_)
    for (int i = 0; i < m->nu; ++i) {
      const char* n = mj_id2name(m, mjOBJ_ACTUATOR, i);
      header_ += std::string(",applied_") + (n ? n : std::to_string(i).c_str());
    }
  for (const std::string& c : extra) header_ += "," + c;
  std::fprintf(file_, "%s\n", header_.c_str());
  std::fflush(file_);
  line_.reserve(4096);
}

RunLog::~RunLog() {
  if (file_) std::fclose(file_);
}

void RunLog::Append(const char* fmt, double value) {
  char buf[48];
  const int n = std::snprintf(buf, sizeof(buf), fmt, value);
  line_.append(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
}

void RunLog::Write(const LogRow& r) {
  line_.clear();
  Append("%.4f", r.time);
  Append(",%.0f", r.phase);
  for (int i = 0; i < 3; ++i) Append(",%.4f", r.goal[i]);
  for (int i = 0; i < nq_; ++i) Append(",%.6g", r.qpos[i]);
  for (int i = 0; i < nv_; ++i) Append(",%.6g", r.qvel[i]);
  for (int i = 0; i < nu_; ++i) Append(",%.6g", r.ctrl[i]);
  Append(",%.6g", r.cost_nominal);
  Append(",%.6g", r.cost_best);
  Append(",%.4f", r.planning_ms);
  if (estimate_)
    for (int i = 0; i < 10; ++i) Append(",%.6g", r.estimate ? r.estimate[i] : NAN);
  if (applied_)
    for (int i = 0; i < nu_; ++i) Append(",%.6g", r.applied ? r.applied[i] : NAN);
  for (int i = 0; i < extra_; ++i) Append(",%.6g", r.extra ? r.extra[i] : NAN);
  std::fputs(line_.c_str(), file_);
  std::fputc('\n', file_);
  std::fflush(file_);
  if (observer_) observer_(line_);
}

}  // namespace wbmppi
