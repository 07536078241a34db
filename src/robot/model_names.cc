#include "wbmppi/robot/model_names.h"

namespace wbmppi {

std::string ModelNames(const mjModel* m, mjtObj type, int n, bool (*keep)(const mjModel*, int)) {
  std::string out;
  for (int i = 0; i < n; ++i) {
    if (keep && !keep(m, i)) continue;
    const char* name = mj_id2name(m, type, i);
    if (name && *name) out += (out.empty() ? "" : ", ") + std::string(name);
  }
  return out.empty() ? "none" : out;
}

}  // namespace wbmppi
