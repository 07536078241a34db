#include "wbmppi/plant/mujoco_model.h"

#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>

#include "wbmppi/config/config_error.h"
#include "wbmppi/plant/box_collision_filter.h"
#include "wbmppi/plant/height_field_contact.h"
#include "wbmppi/plant/scene.h"

namespace wbmppi {

namespace {
void IgnoreWarning(const char*) {}
}  // namespace

void QuietMujocoWarnings() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = IgnoreWarning; });
}

std::string KeyframeXml(const std::vector<KeyframeConfig>& keyframes) {
  if (keyframes.empty()) return "";
  std::ostringstream xml;
  xml.precision(17);
  auto values = [&](const char* attribute, const std::vector<double>& v) {
    if (v.empty()) return;
    xml << " " << attribute << "=\"";
    for (size_t i = 0; i < v.size(); ++i) xml << (i ? " " : "") << v[i];
    xml << "\"";
  };
  xml << "  <keyframe>\n";
  for (const KeyframeConfig& k : keyframes) {
    xml << "    <key name=\"" << k.name << "\"";
    values("qpos", k.qpos);
    values("ctrl", k.ctrl);
    xml << "/>\n";
  }
  xml << "  </keyframe>\n";
  return xml.str();
}

ModelPtr LoadModel(const std::string& path, const std::string& what, const std::string& extra_xml) {
  // Before any model of this process collides (thread-safe, once each).
  InstallHeightFieldContact();
  InstallBoxCollisionFilter();
  if (!std::ifstream(path).good())
    throw ConfigError(what + " model '" + path + "': file not found or not readable");
  char error[1024] = "";
  if (extra_xml.empty()) {
    mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
    if (!m) throw ConfigError(what + " model '" + path + "': " + error);
    return ModelPtr(m);
  }
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string file = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::string text =
      "<mujoco>\n  <include file=\"" + file + "\"/>\n" + extra_xml + "</mujoco>\n";
  const std::string wrapper = dir + "wbmppi_model_wrapper.xml";
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, wrapper.c_str(), static_cast<int>(text.size())) != 0) {
    mj_deleteVFS(&vfs);
    throw ConfigError(what + " model '" + path + "': cannot make its wrapper file");
  }
  std::memcpy(vfs.filedata[vfs.nfile - 1], text.data(), text.size());
  mjModel* m = mj_loadXML(wrapper.c_str(), &vfs, error, sizeof(error));
  mj_deleteVFS(&vfs);
  if (!m) throw ConfigError(what + " model '" + path + "' with the config's additions: " + error);
  return ModelPtr(m);
}

void ApplySolver(mjModel* m, const SolverConfig& s) {
  if (s.timestep > 0) m->opt.timestep = s.timestep;
  if (s.cone == ConeOption::kPyramidal) m->opt.cone = mjCONE_PYRAMIDAL;
  if (s.cone == ConeOption::kElliptic) m->opt.cone = mjCONE_ELLIPTIC;
  if (s.impratio > 0) m->opt.impratio = s.impratio;
  if (s.solver == SolverOption::kPgs) m->opt.solver = mjSOL_PGS;
  if (s.solver == SolverOption::kCg) m->opt.solver = mjSOL_CG;
  if (s.solver == SolverOption::kNewton) m->opt.solver = mjSOL_NEWTON;
  if (s.iterations > 0) m->opt.iterations = s.iterations;
  if (s.tolerance > 0) m->opt.tolerance = s.tolerance;
  if (!s.frictionloss) {
    // Every joint's dry friction but a planar scene box's, which stands for its floor contact.
    const int box = mj_name2id(m, mjOBJ_BODY, kSceneBoxName);
    for (int i = 0; i < m->nv; ++i)
      if (box < 0 || m->jnt_bodyid[m->dof_jntid[i]] != box ||
          m->jnt_type[m->dof_jntid[i]] == mjJNT_FREE)
        m->dof_frictionloss[i] = 0;
    for (int i = 0; i < m->ntendon; ++i) m->tendon_frictionloss[i] = 0;
  }
  if (!s.warmstart) m->opt.disableflags |= mjDSBL_WARMSTART;
  if (s.jacobian == JacobianOption::kDense) m->opt.jacobian = mjJAC_DENSE;
  if (s.jacobian == JacobianOption::kSparse) m->opt.jacobian = mjJAC_SPARSE;
  if (s.jacobian == JacobianOption::kAuto) m->opt.jacobian = mjJAC_AUTO;
}

int KeyframeId(const mjModel* m, const std::string& name, const std::string& what) {
  const int id = mj_name2id(m, mjOBJ_KEY, name.c_str());
  if (id < 0)
    throw ConfigError("field 'model.keyframe': " + what + " model has no keyframe '" + name +
                      "' (keyframes: " + ModelNames(m, mjOBJ_KEY, m->nkey) + ")");
  return id;
}

}  // namespace wbmppi
