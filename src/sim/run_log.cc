#include "wbmppi/sim/run_log.h"

#include <cmath>

#include "wbmppi/config/config_error.h"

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

RunLog::RunLog(const std::string& path, const mjModel* m, bool estimate)
    : nq_(m->nq), nv_(m->nv), nu_(m->nu), estimate_(estimate) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw ConfigError("cannot open log file '" + path + "' for writing");
  std::fprintf(file_, "time,phase,goal_x,goal_y,goal_z");
  for (const auto& c : JointColumns(m, false)) std::fprintf(file_, ",%s", c.c_str());
  for (const auto& c : JointColumns(m, true)) std::fprintf(file_, ",%s", c.c_str());
  for (int i = 0; i < m->nu; ++i) {
    const char* n = mj_id2name(m, mjOBJ_ACTUATOR, i);
    std::fprintf(file_, ",u_%s", n ? n : std::to_string(i).c_str());
  }
  std::fprintf(file_, ",cost_nominal,cost_best,planning_ms");
  if (estimate_)
    std::fprintf(file_, ",est_x,est_y,est_z,est_qw,est_qx,est_qy,est_qz,est_vx,est_vy,est_vz");
  std::fprintf(file_, "\n");
  std::fflush(file_);
}

RunLog::~RunLog() {
  if (file_) std::fclose(file_);
}

void RunLog::Write(const LogRow& r) {
  std::fprintf(file_, "%.4f,%d,%.4f,%.4f,%.4f", r.time, r.phase, r.goal[0], r.goal[1], r.goal[2]);
  for (int i = 0; i < nq_; ++i) std::fprintf(file_, ",%.6g", r.qpos[i]);
  for (int i = 0; i < nv_; ++i) std::fprintf(file_, ",%.6g", r.qvel[i]);
  for (int i = 0; i < nu_; ++i) std::fprintf(file_, ",%.6g", r.ctrl[i]);
  std::fprintf(file_, ",%.6g,%.6g,%.4f", r.cost_nominal, r.cost_best, r.planning_ms);
  if (estimate_)
    for (int i = 0; i < 10; ++i) std::fprintf(file_, ",%.6g", r.estimate ? r.estimate[i] : NAN);
  std::fprintf(file_, "\n");
  std::fflush(file_);
}

}  // namespace wbmppi
