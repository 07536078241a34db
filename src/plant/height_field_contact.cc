#include "wbmppi/plant/height_field_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "wbmppi/config/config_error.h"

namespace wbmppi {
namespace {

// The mark in a height field geom's first user value. A value no MJCF writes by chance, so that a
// model with user data of its own is never taken for a marked one.
constexpr mjtNum kSurfaceMark = 271828.1828;

mjfCollision mujoco_hfield_sphere = nullptr;  // MuJoCo's own entry, set once by the install

int Dispatch(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  // The table is indexed by the lower geom type first: g1 is the height field, g2 the sphere.
  if (HasSurfaceContact(m, g1)) return SphereHeightFieldSurface(m, d, con, g1, g2, margin);
  return mujoco_hfield_sphere(m, d, con, g1, g2, margin);
}

double Dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The nearest point q of triangle (a, b, c) to p, by the Voronoi region of the triangle p lies in:
// a vertex, an edge, or the face.
void NearestOnTriangle(const double p[3], const double a[3], const double b[3], const double c[3],
                       double q[3]) {
  double ab[3], ac[3], ap[3];
  for (int k = 0; k < 3; ++k) ab[k] = b[k] - a[k], ac[k] = c[k] - a[k], ap[k] = p[k] - a[k];
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  auto set = [&](const double o[3], const double u[3], double s, const double v[3], double t) {
    for (int k = 0; k < 3; ++k) q[k] = o[k] + s * u[k] + t * v[k];
  };
  const double zero[3] = {0, 0, 0};
  if (d1 <= 0 && d2 <= 0) return set(a, zero, 0, zero, 0);
  double bp[3], cp[3];
  for (int k = 0; k < 3; ++k) bp[k] = p[k] - b[k], cp[k] = p[k] - c[k];
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return set(b, zero, 0, zero, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return set(a, ab, d1 / (d1 - d3), zero, 0);
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return set(c, zero, 0, zero, 0);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return set(a, ac, d2 / (d2 - d6), zero, 0);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double bc[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
    return set(b, bc, (d4 - d3) / ((d4 - d3) + (d5 - d6)), zero, 0);
  }
  const double inv = 1 / (va + vb + vc);
  set(a, ab, vb * inv, ac, vc * inv);
}

// The grid in its geom's frame: vertex (r, c) at x = c dx - sx, y = r dy - sy, z = data(r, c) sz.
// Each cell's two triangles share the diagonal from (r, c) to (r + 1, c + 1), as MuJoCo's prisms
// do.
struct Grid {
  const float* data;
  int nrow, ncol;
  double sx, sy, sz, dx, dy;
  void Vertex(int r, int c, double v[3]) const {
    v[0] = c * dx - sx;
    v[1] = r * dy - sy;
    v[2] = data[r * ncol + c] * sz;
  }
};

}  // namespace

std::string SurfaceContactXml() { return "  <size nuser_geom=\"1\"/>\n"; }

bool HasSurfaceContact(const mjModel* m, int g) {
  return m->nuser_geom == 1 && m->geom_type[g] == mjGEOM_HFIELD && m->geom_user[g] == kSurfaceMark;
}

void InstallHeightFieldContact() {
  static std::once_flag once;
  std::call_once(once, [] {
    mujoco_hfield_sphere = mjCOLLISIONFUNC[mjGEOM_HFIELD][mjGEOM_SPHERE];
    mjCOLLISIONFUNC[mjGEOM_HFIELD][mjGEOM_SPHERE] = Dispatch;
  });
}

void MarkSurfaceContact(mjModel* m, const std::string& what) {
  if (m->nuser_geom != 1)
    throw ConfigError("field 'model.planner_hfield_contact': " + what + " has " +
                      std::to_string(m->nuser_geom) +
                      " geom user values (the surface contact needs its MJCF to have none)");
  // The room is SurfaceContactXml's: an MJCF's own geom user data would be overwritten.
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_user[g] != 0)
      throw ConfigError("field 'model.planner_hfield_contact': " + what +
                        " has geom user data of its own (the surface contact needs its MJCF to "
                        "have none)");
  int marked = 0;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_type[g] == mjGEOM_HFIELD) {
      m->geom_user[g] = kSurfaceMark;
      ++marked;
    }
  if (marked == 0)
    throw ConfigError("field 'model.planner_hfield_contact': " + what +
                      " has no height field (allowed: prisms for a model without one)");
  InstallHeightFieldContact();
}

int SphereHeightFieldSurface(const mjModel* m, const mjData* d, mjContact* con, int hfield,
                             int sphere, mjtNum margin) {
  const int hf = m->geom_dataid[hfield];
  const mjtNum* size = m->hfield_size + 4 * hf;
  Grid grid{m->hfield_data + m->hfield_adr[hf],
            m->hfield_nrow[hf],
            m->hfield_ncol[hf],
            size[0],
            size[1],
            size[2],
            0,
            0};
  grid.dx = 2 * grid.sx / (grid.ncol - 1);
  grid.dy = 2 * grid.sy / (grid.nrow - 1);
  const mjtNum* hpos = d->geom_xpos + 3 * hfield;
  const mjtNum* hmat = d->geom_xmat + 9 * hfield;
  const double radius = m->geom_size[3 * sphere];
  const double reach = radius + margin;

  // The sphere's centre in the grid's frame.
  double rel[3], p[3];
  for (int k = 0; k < 3; ++k) rel[k] = d->geom_xpos[3 * sphere + k] - hpos[k];
  mju_mulMatTVec(p, hmat, rel, 3, 3);
  if (p[0] + reach < -grid.sx || p[0] - reach > grid.sx || p[1] + reach < -grid.sy ||
      p[1] - reach > grid.sy)
    return 0;
  auto cell = [](double v, double s, double step, int n) {
    return std::clamp(static_cast<int>(std::floor((v + s) / step)), 0, n - 2);
  };

  double dist = 0, normal[3] = {0, 0, 1};
  // A centre below the surface: the triangle under it gives the normal and the depth.
  bool below = false;
  if (std::fabs(p[0]) <= grid.sx && std::fabs(p[1]) <= grid.sy) {
    const int c = cell(p[0], grid.sx, grid.dx, grid.ncol),
              r = cell(p[1], grid.sy, grid.dy, grid.nrow);
    const double u = (p[0] + grid.sx) / grid.dx - c, v = (p[1] + grid.sy) / grid.dy - r;
    const double z00 = grid.data[r * grid.ncol + c] * grid.sz;
    const double z01 = grid.data[r * grid.ncol + c + 1] * grid.sz;
    const double z10 = grid.data[(r + 1) * grid.ncol + c] * grid.sz;
    const double z11 = grid.data[(r + 1) * grid.ncol + c + 1] * grid.sz;
    double h, gx, gy;
    if (u >= v) {
      h = z00 + u * (z01 - z00) + v * (z11 - z01);
      gx = (z01 - z00) / grid.dx, gy = (z11 - z01) / grid.dy;
    } else {
      h = z00 + v * (z10 - z00) + u * (z11 - z10);
      gx = (z11 - z10) / grid.dx, gy = (z10 - z00) / grid.dy;
    }
    if (p[2] <= h) {
      const double len = std::sqrt(gx * gx + gy * gy + 1);
      normal[0] = -gx / len, normal[1] = -gy / len, normal[2] = 1 / len;
      dist = (p[2] - h) / len - radius;
      below = true;
    }
  }
  if (!below) {
    // The nearest point of every triangle within the sphere's reach.
    const int c0 = cell(p[0] - reach, grid.sx, grid.dx, grid.ncol);
    const int c1 = cell(p[0] + reach, grid.sx, grid.dx, grid.ncol);
    const int r0 = cell(p[1] - reach, grid.sy, grid.dy, grid.nrow);
    const int r1 = cell(p[1] + reach, grid.sy, grid.dy, grid.nrow);
    double best = std::numeric_limits<double>::infinity(), nearest[3] = {0, 0, 0};
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        double v00[3], v01[3], v10[3], v11[3];
        grid.Vertex(r, c, v00);
        grid.Vertex(r, c + 1, v01);
        grid.Vertex(r + 1, c, v10);
        grid.Vertex(r + 1, c + 1, v11);
        const double top = std::max(std::max(v00[2], v01[2]), std::max(v10[2], v11[2]));
        if (p[2] - reach > top) continue;
        for (int t = 0; t < 2; ++t) {
          double q[3];
          if (t == 0)
            NearestOnTriangle(p, v00, v01, v11, q);
          else
            NearestOnTriangle(p, v00, v11, v10, q);
          const double e[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
          const double d2 = Dot(e, e);
          if (d2 < best) {
            best = d2;
            for (int k = 0; k < 3; ++k) nearest[k] = q[k];
          }
        }
      }
    if (!(best <= reach * reach)) return 0;
    const double len = std::sqrt(best);
    if (len > 1e-12)
      for (int k = 0; k < 3; ++k) normal[k] = (p[k] - nearest[k]) / len;
    dist = len - radius;
  }
  if (dist > margin) return 0;

  // Into the world: the normal, and the point halfway between the two surfaces.
  double pos[3];
  for (int k = 0; k < 3; ++k) pos[k] = p[k] - normal[k] * (radius + dist / 2);
  mju_mulMatVec(con->pos, hmat, pos, 3, 3);
  for (int k = 0; k < 3; ++k) con->pos[k] += hpos[k];
  mju_mulMatVec(con->frame, hmat, normal, 3, 3);
  mju_zero3(con->frame + 3);
  mju_zero3(con->frame + 6);
  con->dist = dist;
  return 1;
}

}  // namespace wbmppi
