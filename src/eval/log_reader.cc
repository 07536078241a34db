#include "wbmppi/eval/log_reader.h"

#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"
#include "wbmppi/eval/run_log.h"

namespace wbmppi {

namespace {
constexpr int kFirstStateColumn = 5;  // time, phase, goal_x, goal_y, goal_z
}  // namespace

LogParser::LogParser(const std::string& header, const mjModel* model, bool full)
    : nq_(model->nq), nv_(full ? model->nv : 0), nu_(full ? model->nu : 0) {
  std::stringstream ss(header);
  std::string col;
  std::vector<std::string> cols;
  while (std::getline(ss, col, ',')) cols.push_back(col);
  if (cols.size() < 5 || cols[0] != "time" || cols[1] != "phase" || cols[2] != "goal_x")
    throw ConfigError("log: header does not start with time,phase,goal_x,goal_y,goal_z");
  const std::vector<std::string> expected = LogStateColumns(model);
  const int n = nq_ + nv_ + nu_;
  for (int i = 0; i < n; ++i) {
    const int c = kFirstStateColumn + i;
    const std::string have = c < static_cast<int>(cols.size()) ? cols[c] : "(none)";
    if (have != expected[i])
      throw ConfigError("log: column " + std::to_string(c + 1) + " is '" + have +
                        "', the model's is '" + expected[i] +
                        "' (a log of another model or config?)");
  }
}

bool LogParser::Parse(const std::string& line, LoggedState* out) const {
  const char* p = line.c_str();
  char* end = nullptr;
  out->qpos.resize(nq_);
  out->qvel.resize(nv_);
  out->ctrl.resize(nu_);
  const int last = kFirstStateColumn + nq_ + nv_ + nu_;
  for (int c = 0; c < last; ++c) {
    const double v = std::strtod(p, &end);
    if (end == p) return false;
    const int s = c - kFirstStateColumn;
    if (c == 0)
      out->time = v;
    else if (c == 1)
      out->phase = static_cast<int>(v);
    else if (c < kFirstStateColumn)
      out->goal[c - 2] = v;
    else if (s < nq_)
      out->qpos[s] = v;
    else if (s < nq_ + nv_)
      out->qvel[s - nq_] = v;
    else
      out->ctrl[s - nq_ - nv_] = v;
    p = end;
    if (*p == ',') ++p;
  }
  return true;
}

std::vector<LoggedState> ReadLog(const std::string& path, const mjModel* model) {
  std::ifstream in(path);
  if (!in) throw IoError("log '" + path + "' not found or not readable");
  std::string header, line;
  std::getline(in, header);
  std::unique_ptr<LogParser> parser;
  try {
    parser = std::make_unique<LogParser>(header, model, true);
  } catch (const ConfigError& e) {
    throw ConfigError("'" + path + "': " + std::string(e.what()).substr(5));  // less "log: "
  }
  std::vector<LoggedState> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    LoggedState s;
    if (!parser->Parse(line, &s))
      throw ConfigError("log '" + path + "' line " + std::to_string(n) + ": malformed row");
    rows.push_back(std::move(s));
  }
  return rows;
}

}  // namespace wbmppi
