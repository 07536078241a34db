#include "wbmppi/render/run_video.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <sstream>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"
#include "wbmppi/plant/scene.h"

namespace wbmppi {

FrameMaker::FrameMaker(const RunConfig& config, const std::string& mp4, const std::string& hashes)
    : config_(config) {
  model_ =
      LoadScene(config.model.plant, "plant", config.scene, KeyframeXml(config.model.keyframes));
  ApplySolver(model_.get(), config.model.plant_solver);
  ApplyMotorPd(model_.get(), config.robot.motor_pd);
  data_ = DataPtr(mj_makeData(model_.get()));
  const int root = RobotDescription::FromModel(model_.get(), config.robot, "video").root_body;
  renderer_ = std::make_unique<OffscreenRenderer>(model_.get(), config.video, root);
  writer_ = std::make_unique<VideoWriter>(mp4, config.video.width, config.video.height,
                                          config.video.fps, config.video.crf);
  if (!hashes.empty()) {
    hashes_.open(hashes);
    if (!hashes_) throw IoError("cannot write '" + hashes + "'");
  }
  // Waypoints of the walk family: fixed-target goal positions, and the box target of box tasks
  // (other kinds: the logged goal alone).
  if (config.task.section) return;
  for (const GoalPhase& g : config.task.goals)
    if (g.target == GoalTarget::kFixed)
      markers_.waypoints.push_back({g.position[0], g.position[1], g.position[2]});
  if (mj_name2id(model_.get(), mjOBJ_BODY, config.task.box_body.c_str()) >= 0)
    markers_.waypoints.push_back({config.task.box_target[0], config.task.box_target[1], 0.02});
}

void FrameMaker::Emit(const LoggedState& s) {
  mjData* d = data_.get();
  std::memcpy(d->qpos, s.qpos.data(), sizeof(double) * model_->nq);
  mju_zero(d->qvel, model_->nv);
  d->time = s.time;
  mj_forward(model_.get(), d);
  markers_.goal = s.goal;
  markers_.has_goal = true;
  renderer_->Render(d, markers_, &rgb_);
  writer_->Write(rgb_);
  if (hashes_)
    hashes_ << frame_ << " " << s.time << " " << std::hex << FrameHash(rgb_) << std::dec << "\n";
  ++frame_;
}

void FrameMaker::Add(const LoggedState& s) {
  if (!have_prev_) {
    t0_ = s.time;
  } else {
    while (s.time > t0_ + frame_ / config_.video.fps + 1e-9) Emit(prev_);
  }
  prev_ = s;
  have_prev_ = true;
}

long FrameMaker::Finish() {
  if (have_prev_)
    while (t0_ + frame_ / config_.video.fps <= prev_.time + 1e-9) Emit(prev_);
  have_prev_ = false;
  if (writer_ && !writer_->Close()) throw ConfigError("video: ffmpeg failed");
  if (hashes_) hashes_.close();
  return frame_;
}

VideoRecorder::VideoRecorder(const RunConfig& config, const std::string& header,
                             const std::string& mp4, const std::string& hashes, bool defer)
    : defer_(defer), thread_(&VideoRecorder::Loop, this, config, header, mp4, hashes) {}

VideoRecorder::~VideoRecorder() { Finish(); }

void VideoRecorder::Push(const std::string& line) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(line);
  }
  cv_.notify_one();
}

long VideoRecorder::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
  return frames_;
}

std::string VideoRecorder::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void VideoRecorder::Loop(RunConfig config, std::string header, std::string mp4,
                         std::string hashes) {
  // Lowest CPU priority for this thread and the renderer's worker threads it starts (Linux nice
  // is per thread and inherited): frames wait, the planner and the plant do not.
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
  if (defer_) {  // not even the renderer's set-up before the run is over
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return done_; });
  }
  try {
    FrameMaker maker(config, mp4, hashes);
    const LogParser parser(header, maker.model());
    LoggedState s;
    for (;;) {
      std::string line;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return done_ || !queue_.empty(); });
        if (queue_.empty()) break;
        line = std::move(queue_.front());
        queue_.pop_front();
      }
      if (parser.Parse(line, &s)) maker.Add(s);
    }
    frames_ = maker.Finish();
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = e.what();
  }
}

long RenderRun(const std::string& run_dir, const std::string& mp4, const std::string& hashes,
               const std::vector<std::string>& overrides) {
  const std::string cfg = run_dir + "/config.yaml", log = run_dir + "/log.csv";
  const RunConfig config = LoadRunConfig(cfg, overrides);
  std::ifstream in(log);
  if (!in) throw IoError("render: '" + log + "' not found or not readable");
  std::string header, line;
  std::getline(in, header);
  FrameMaker maker(config, mp4, hashes);
  const LogParser parser(header, maker.model());
  LoggedState s;
  while (std::getline(in, line))
    if (parser.Parse(line, &s)) maker.Add(s);
  return maker.Finish();
}

}  // namespace wbmppi
