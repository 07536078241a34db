#include "wbmppi/render/offscreen_renderer.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "wbmppi/config/io_error.h"

namespace wbmppi {

struct OffscreenRenderer::Impl {
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> buffer;  // OSMesa's color buffer (RGBA)
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  const mjModel* model = nullptr;
  std::vector<unsigned char> flipped;

  ~Impl() {
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
    if (gl) OSMesaDestroyContext(gl);
  }
};

OffscreenRenderer::OffscreenRenderer(mjModel* m, const VideoConfig& config, int track_body)
    : impl_(std::make_unique<Impl>()), config_(config) {
  Impl& r = *impl_;
  r.model = m;
  r.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!r.gl) throw IoError("render: OSMesaCreateContextExt failed");
  // The default window buffer only hosts the context; MuJoCo draws into its offscreen buffer.
  r.buffer.assign(static_cast<std::size_t>(config.width) * config.height * 4, 0);
  if (!OSMesaMakeCurrent(r.gl, r.buffer.data(), GL_UNSIGNED_BYTE, config.width, config.height))
    throw IoError("render: OSMesaMakeCurrent failed");
  mjv_defaultScene(&r.scene);
  mjv_defaultCamera(&r.camera);
  mjv_defaultOption(&r.option);
  mjr_defaultContext(&r.context);
  mjv_makeScene(m, &r.scene, 2000);
  // The offscreen buffer must hold the frame.
  m->vis.global.offwidth = std::max(m->vis.global.offwidth, config.width);
  m->vis.global.offheight = std::max(m->vis.global.offheight, config.height);
  mjr_makeContext(m, &r.context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  if (r.context.currentBuffer != mjFB_OFFSCREEN) throw IoError("render: no offscreen framebuffer");
  r.camera.type = track_body >= 0 ? mjCAMERA_TRACKING : mjCAMERA_FREE;
  r.camera.trackbodyid = track_body;
  r.camera.distance = config.distance;
  r.camera.azimuth = config.azimuth;
  r.camera.elevation = config.elevation;
}

OffscreenRenderer::~OffscreenRenderer() = default;

void OffscreenRenderer::SetFixedCamera(const std::array<double, 3>& lookat) {
  impl_->camera.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) impl_->camera.lookat[i] = lookat[i];
}

namespace {

void AddSphere(mjvScene* s, const std::array<double, 3>& p, double radius, const float rgba[4]) {
  if (s->ngeom >= s->maxgeom) return;
  mjvGeom* g = s->geoms + s->ngeom++;
  const mjtNum size[3] = {radius, radius, radius};
  const mjtNum pos[3] = {p[0], p[1], p[2]};
  mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba);
  g->category = mjCAT_DECOR;
}

}  // namespace

void OffscreenRenderer::Render(const mjData* d, const Markers& markers,
                               std::vector<std::uint8_t>* rgb) {
  Impl& r = *impl_;
  mjvPerturb perturb;
  mjv_defaultPerturb(&perturb);
  mjv_updateScene(r.model, const_cast<mjData*>(d), &r.option, &perturb, &r.camera, mjCAT_ALL,
                  &r.scene);
  if (config_.draw_goals) {
    static const float kWaypoint[4] = {0.6f, 0.6f, 0.6f, 0.6f};
    static const float kGoal[4] = {0.1f, 0.8f, 0.2f, 0.8f};
    for (const auto& w : markers.waypoints) AddSphere(&r.scene, w, 0.03, kWaypoint);
    if (markers.has_goal) AddSphere(&r.scene, markers.goal, 0.045, kGoal);
  }
  const mjrRect viewport = {0, 0, config_.width, config_.height};
  mjr_render(viewport, &r.scene, &r.context);
  const std::size_t row = static_cast<std::size_t>(config_.width) * 3;
  r.flipped.resize(row * config_.height);
  mjr_readPixels(r.flipped.data(), nullptr, viewport, &r.context);
  rgb->resize(row * config_.height);
  for (int y = 0; y < config_.height; ++y)  // OpenGL rows are bottom to top
    std::memcpy(rgb->data() + y * row, r.flipped.data() + (config_.height - 1 - y) * row, row);
}

}  // namespace wbmppi
