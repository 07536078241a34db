// `wbmppi view`: an interactive window (GLFW + MuJoCo's renderer) over a LiveSession. Keys and
// clicks become LiveSession commands through HandleKey / HandleClick, which a --script replays
// through the same path (used by the Xvfb test).
#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "commands.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/live_session.h"
#include "wbmppi/plant/scene.h"

namespace wbmppi::app {

namespace {

struct ViewerState {
  int term = 0;  ///< selected cost term
  bool quit = false;
};

// Every key binding, for the GUI and for --script alike.
void HandleKey(LiveSession& s, ViewerState& v, int key, int mods, int terms) {
  const bool shift = mods & GLFW_MOD_SHIFT;
  const double up = 1.25, down = 1 / 1.25;
  const LiveSnapshot snap = s.Snapshot();
  switch (key) {
    case GLFW_KEY_ESCAPE:
      v.quit = true;
      break;
    case GLFW_KEY_SPACE:
      s.TogglePause();
      break;
    case GLFW_KEY_N:
      s.StepOnce();
      break;
    case GLFW_KEY_UP:
      s.MoveGoal(0.1, 0);
      break;
    case GLFW_KEY_DOWN:
      s.MoveGoal(-0.1, 0);
      break;
    case GLFW_KEY_LEFT:
      s.MoveGoal(0, 0.1);
      break;
    case GLFW_KEY_RIGHT:
      s.MoveGoal(0, -0.1);
      break;
    case GLFW_KEY_PAGE_UP:
      s.JumpPhase(1);
      break;
    case GLFW_KEY_PAGE_DOWN:
      s.JumpPhase(-1);
      break;
    case GLFW_KEY_TAB:
      v.term = (v.term + (shift ? terms - 1 : 1)) % std::max(1, terms);
      break;
    case GLFW_KEY_EQUAL:
      s.ScaleWeight(v.term, up);
      break;
    case GLFW_KEY_MINUS:
      s.ScaleWeight(v.term, down);
      break;
    case GLFW_KEY_L:
      s.ScaleLambda(shift ? down : up);
      break;
    case GLFW_KEY_S:
      s.ScaleSigma(shift ? down : up);
      break;
    case GLFW_KEY_A:
      s.SetSamples(snap.samples + (shift ? -5 : 5));
      break;
    case GLFW_KEY_H:
      s.SetHorizon(snap.horizon + (shift ? -5 : 5));
      break;
    case GLFW_KEY_P:
      s.CycleAlgorithm(shift ? -1 : 1);
      break;
    default:
      break;
  }
}

struct Gui {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  LiveSession* session = nullptr;
  ViewerState state;
  int terms = 0;
};

Gui* g_gui = nullptr;

void OnKey(GLFWwindow*, int key, int, int action, int mods) {
  if (action == GLFW_PRESS || action == GLFW_REPEAT)
    HandleKey(*g_gui->session, g_gui->state, key, mods, g_gui->terms);
}

// Ctrl + left click on the floor: the goal goes there.
void OnClick(GLFWwindow* w, int button, int action, int mods) {
  if (button != GLFW_MOUSE_BUTTON_LEFT || action != GLFW_PRESS || !(mods & GLFW_MOD_CONTROL))
    return;
  double x, y;
  int width, height;
  glfwGetCursorPos(w, &x, &y);
  glfwGetWindowSize(w, &width, &height);
  mjtNum pos[3];
  int geom = -1, skin = -1;
  const mjtNum aspect = static_cast<mjtNum>(width) / height;
  if (mjv_select(g_gui->model, g_gui->data, &g_gui->option, aspect, x / width,
                 (height - y) / height, &g_gui->scene, pos, &geom, &skin) >= 0)
    g_gui->session->SetGoal(pos[0], pos[1]);
}

int KeyCode(const std::string& name) {
  static const std::pair<const char*, int> kKeys[] = {{"space", GLFW_KEY_SPACE},
                                                      {"n", GLFW_KEY_N},
                                                      {"up", GLFW_KEY_UP},
                                                      {"down", GLFW_KEY_DOWN},
                                                      {"left", GLFW_KEY_LEFT},
                                                      {"right", GLFW_KEY_RIGHT},
                                                      {"pageup", GLFW_KEY_PAGE_UP},
                                                      {"pagedown", GLFW_KEY_PAGE_DOWN},
                                                      {"tab", GLFW_KEY_TAB},
                                                      {"=", GLFW_KEY_EQUAL},
                                                      {"-", GLFW_KEY_MINUS},
                                                      {"l", GLFW_KEY_L},
                                                      {"s", GLFW_KEY_S},
                                                      {"a", GLFW_KEY_A},
                                                      {"h", GLFW_KEY_H},
                                                      {"p", GLFW_KEY_P},
                                                      {"escape", GLFW_KEY_ESCAPE}};
  for (const auto& [n, k] : kKeys)
    if (name == n) return k;
  throw ConfigError("view --script: unknown key '" + name + "'");
}

// --script: lines "TIME KEY [shift]" (TIME in seconds of wall time since start).
struct ScriptEvent {
  double time;
  int key, mods;
};

std::vector<ScriptEvent> LoadScript(const std::string& path) {
  std::vector<ScriptEvent> events;
  if (path.empty()) return events;
  std::ifstream in(path);
  if (!in) throw ConfigError("view --script: '" + path + "' not found");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    ScriptEvent e{};
    std::string key, mod;
    if (!(ss >> e.time >> key))
      throw ConfigError("view --script " + path + ":" + std::to_string(n) + ": expected TIME KEY");
    ss >> mod;
    e.key = KeyCode(key);
    e.mods = mod == "shift" ? GLFW_MOD_SHIFT : 0;
    events.push_back(e);
  }
  return events;
}

void Overlay(const LiveSnapshot& s, const ViewerState& v, const mjrRect& view, mjrContext* c) {
  char left[2048], right[2048];
  std::snprintf(
      left, sizeof(left),
      "time\nplanning\nstale "
      "plans\nsamples cut\nphase\nplanner\nlambda\nsigma[0]\nsamples\nrollouts\nhorizon\ncost\n%s",
      s.paused ? "PAUSED" : "");
  std::string weights;
  for (std::size_t i = 0; i < s.weights.size(); ++i) {
    char buf[128];
    std::snprintf(buf, sizeof(buf), "%s%s %.3g\n", static_cast<int>(i) == v.term ? "> " : "  ",
                  i < s.terms.size() ? s.terms[i].c_str() : "?", s.weights[i]);
    weights += buf;
  }
  std::snprintf(right, sizeof(right),
                "%.2f s\n%.0f Hz\n%.1f %%\n%.1f %%\n%d / %d\n%s\n%.4g\n%.3g\n%d\n%d\n%d\n%.4g\n",
                s.time, s.planning_hz, 100.0 * s.stale_plan_fraction,
                100.0 * s.samples_not_run_fraction, s.phase + 1, s.phases, s.algorithm.c_str(),
                s.lambda, s.sigma0, s.samples, s.rollouts, s.horizon, s.cost_nominal);
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, view, left, right, c);
  if (s.identifying) {  // the online identifier's estimate under the weights
    weights += "\nidentified\n";
    for (int i = 0; i < kIdentifiedParameters; ++i) {
      if (!s.id_estimated[i]) continue;
      char buf[128];
      if (s.id_identified[i])
        std::snprintf(buf, sizeof(buf), "  %s %.3g +- %.2g\n", IdentifiedParameterName(i),
                      s.id_mean[i], s.id_std[i]);
      else
        std::snprintf(buf, sizeof(buf), "  %s not revealed\n", IdentifiedParameterName(i));
      weights += buf;
    }
  }
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, view, "cost weights (Tab, =, -)", weights.c_str(), c);
  mjr_overlay(
      mjFONT_NORMAL, mjGRID_BOTTOMLEFT, view,
      "space pause  n step  arrows/ctrl-click goal  PgUp/PgDn phase  l/L lambda  s/S sigma  "
      "a/A samples  h/H horizon  p/P planner  Esc quit",
      nullptr, c);
}

bool WritePpm(const std::string& path, const mjrRect& view, mjrContext* context) {
  const int w = view.width, h = view.height;
  std::vector<unsigned char> rgb(static_cast<std::size_t>(w) * h * 3);
  mjr_readPixels(rgb.data(), nullptr, view, context);
  std::ofstream out(path, std::ios::binary);
  out << "P6\n" << w << " " << h << "\n255\n";
  for (int y = h - 1; y >= 0; --y) out.write(reinterpret_cast<char*>(&rgb[y * w * 3]), w * 3);
  return out.good();
}

// Whether OpenGL here draws in software: the renderer string of a hidden 1 x 1 window's context.
bool SoftwareRenderer() {
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  GLFWwindow* probe = glfwCreateWindow(1, 1, "wbmppi probe", nullptr, nullptr);
  glfwWindowHint(GLFW_VISIBLE, GLFW_TRUE);
  if (!probe) return false;
  glfwMakeContextCurrent(probe);
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const bool software =
      r && (std::strstr(r, "llvmpipe") || std::strstr(r, "softpipe") || std::strstr(r, "Software"));
  glfwMakeContextCurrent(nullptr);
  glfwDestroyWindow(probe);
  return software;
}

}  // namespace

int ViewCommand(const ViewOptions& o) {
  const RunConfig config = LoadRunConfig(o.config, o.sets);
  const std::vector<ScriptEvent> script = LoadScript(o.script);
  if (!glfwInit()) throw ConfigError("view: cannot initialise GLFW (no display? try xvfb-run)");
  // A software renderer (Mesa's llvmpipe under xvfb, a VM without a GPU) draws on the cores the
  // planner needs: there the window goes without multisampling, shadows and reflections, and
  // draws 10 frames a second unless --fps says otherwise.
  const bool software = SoftwareRenderer();
  const double fps = o.fps > 0 ? o.fps : software ? 10.0 : 30.0;
  if (software)
    std::fprintf(stderr, "view: software renderer: plain drawing at %g frames/s\n", fps);
  glfwWindowHint(GLFW_SAMPLES, software ? 0 : 4);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "wbmppi view", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    throw IoError("view: cannot open a window");
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);

  Gui gui;
  g_gui = &gui;
  ModelPtr model =
      LoadScene(config.model.plant, "plant", config.scene, KeyframeXml(config.model.keyframes));
  ApplySolver(model.get(), config.model.plant_solver);
  ApplyMotorPd(model.get(), config.robot.motor_pd);
  DataPtr data(mj_makeData(model.get()));
  gui.model = model.get();
  gui.data = data.get();
  mjv_defaultScene(&gui.scene);
  mjv_defaultCamera(&gui.camera);
  mjv_defaultOption(&gui.option);
  mjr_defaultContext(&gui.context);
  mjv_makeScene(gui.model, &gui.scene, 2000);
  mjr_makeContext(gui.model, &gui.context, mjFONTSCALE_100);
  if (software) {  // the CPU draws: no shadow map (the humanoid's is 4096 px square), no mirror
    gui.scene.flags[mjRND_SHADOW] = 0;
    gui.scene.flags[mjRND_REFLECTION] = 0;
  }
  gui.camera.type = mjCAMERA_TRACKING;
  gui.camera.trackbodyid = RobotDescription::FromModel(gui.model, config.robot, "view").root_body;
  gui.camera.distance = config.video.distance * 1.3;
  gui.camera.azimuth = config.video.azimuth;
  gui.camera.elevation = config.video.elevation;
  gui.terms = static_cast<int>(config.task.costs.size());

  LiveSession session(config);
  gui.session = &session;
  glfwSetKeyCallback(window, OnKey);
  glfwSetMouseButtonCallback(window, OnClick);
  // Draws the newest snapshot into the window's back buffer; returns the viewport.
  auto draw = [&] {
    const LiveSnapshot s = session.Snapshot();
    mju_copy(gui.data->qpos, s.qpos.data(), gui.model->nq);
    mj_forward(gui.model, gui.data);
    mjvPerturb perturb;
    mjv_defaultPerturb(&perturb);
    mjv_updateScene(gui.model, gui.data, &gui.option, &perturb, &gui.camera, mjCAT_ALL, &gui.scene);
    if (gui.scene.ngeom < gui.scene.maxgeom) {
      mjvGeom* g = gui.scene.geoms + gui.scene.ngeom++;
      const mjtNum size[3] = {0.05, 0.05, 0.05}, pos[3] = {s.goal[0], s.goal[1], s.goal[2]};
      const float rgba[4] = {0.1f, 0.8f, 0.2f, 0.8f};
      mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba);
      g->category = mjCAT_DECOR;
    }
    mjrRect view = {0, 0, 0, 0};
    glfwGetFramebufferSize(window, &view.width, &view.height);
    mjr_render(view, &gui.scene, &gui.context);
    Overlay(s, gui.state, view, &gui.context);
    return view;
  };
  session.Start();
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t next_event = 0;
  const std::chrono::duration<double> frame(1.0 / fps);
  auto next_frame = t0;
  while (!glfwWindowShouldClose(window) && !gui.state.quit) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    while (next_event < script.size() && script[next_event].time <= wall) {
      HandleKey(session, gui.state, script[next_event].key, script[next_event].mods, gui.terms);
      ++next_event;
    }
    if (o.duration > 0 && wall >= o.duration) break;
    session.Check();  // an error on the plant or planner thread ends the viewer with its code
    draw();
    glfwSwapBuffers(window);
    glfwPollEvents();
    // At most fps frames a second: the next frame is due one frame period after this one's.
    next_frame += std::chrono::duration_cast<std::chrono::steady_clock::duration>(frame);
    const auto now = std::chrono::steady_clock::now();
    if (next_frame > now)
      std::this_thread::sleep_until(next_frame);
    else
      next_frame = now;  // a slow frame does not make the next ones race
  }
  session.WaitApplied();
  const LiveSnapshot s = session.Snapshot();
  if (!o.screenshot.empty()) {  // one more frame, read back before it is swapped
    const mjrRect view = draw();
    if (!WritePpm(o.screenshot, view, &gui.context))
      std::fprintf(stderr, "view: cannot write %s\n", o.screenshot.c_str());
  }
  session.Stop();
  if (!o.status.empty()) {
    nlohmann::json j;
    j["time_s"] = s.time;
    const RobotDescription robot = RobotDescription::FromModel(gui.model, config.robot, "view");
    if (robot.floating()) {
      const int root = robot.root_qpos;
      j["trunk"] = {s.qpos[root], s.qpos[root + 1], s.qpos[root + 2]};
    } else {  // a fixed base: its body's place in the world
      DataPtr d(mj_makeData(gui.model));
      mju_copy(d->qpos, s.qpos.data(), gui.model->nq);
      mj_kinematics(gui.model, d.get());
      const double* p = d->xpos + 3 * robot.root_body;
      j["trunk"] = {p[0], p[1], p[2]};
    }
    j["goal"] = s.goal;
    j["phase"] = s.phase;
    j["paused"] = s.paused;
    j["lambda"] = s.lambda;
    j["sigma0"] = s.sigma0;
    j["samples"] = s.samples;
    j["horizon"] = s.horizon;
    j["algorithm"] = s.algorithm;
    j["rollouts"] = s.rollouts;
    j["weights"] = s.weights;
    j["terms"] = s.terms;
    j["planning_hz"] = s.planning_hz;
    j["stale_plan_fraction"] = s.stale_plan_fraction;
    j["samples_not_run_fraction"] = s.samples_not_run_fraction;
    j["commands_applied"] = s.commands_applied;
    if (s.identifying) {
      nlohmann::json id = nlohmann::json::object();
      for (int i = 0; i < kIdentifiedParameters; ++i)
        if (s.id_estimated[i])
          id[IdentifiedParameterName(i)] = {
              {"identified", s.id_identified[i]}, {"estimate", s.id_mean[i]}, {"std", s.id_std[i]}};
      j["identification"] = id;
    }
    std::ofstream(o.status) << j.dump(2) << "\n";
  }
  mjr_freeContext(&gui.context);
  mjv_freeScene(&gui.scene);
  glfwDestroyWindow(window);
  glfwTerminate();
  return 0;
}

}  // namespace wbmppi::app
