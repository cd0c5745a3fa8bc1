#include "gl_resources.h"

#include <cstring>

namespace kinecal::render {
namespace {

bool Differs(const char* what, std::string* why) {
  if (why != nullptr) *why = what;
  return false;
}

template <typename T>
bool SameArray(const T* a, const T* b, int n) {
  return n == 0 || std::memcmp(a, b, sizeof(T) * static_cast<std::size_t>(n)) == 0;
}

}  // namespace

bool SameGlResources(const mjModel* a, const mjModel* b, std::string* why) {
  if (a->nmesh != 0 || b->nmesh != 0 || a->nhfield != 0 || b->nhfield != 0 || a->nskin != 0 ||
      b->nskin != 0) {
    return Differs("meshes, height fields or skins (not compared)", why);
  }
  mjVisual va = a->vis, vb = b->vis;
  va.global.fovy = vb.global.fovy = 0.0f;
  // The headlight is read by mjv_updateScene for every picture, not by mjr_makeContext: two
  // cells lit differently (kinecal/sim/appearance.h) share a render context.
  va.headlight = vb.headlight;
  if (std::memcmp(&va, &vb, sizeof(mjVisual)) != 0) return Differs("visual settings", why);
  if (a->stat.extent != b->stat.extent) return Differs("statistic extent", why);
  if (a->ntex != b->ntex || a->ntexdata != b->ntexdata || !SameArray(a->tex_type, b->tex_type, a->ntex) ||
      !SameArray(a->tex_width, b->tex_width, a->ntex) ||
      !SameArray(a->tex_height, b->tex_height, a->ntex) ||
      !SameArray(a->tex_adr, b->tex_adr, a->ntex) ||
      !SameArray(a->tex_rgb, b->tex_rgb, a->ntexdata)) {
    return Differs("textures", why);
  }
  // Plane grids: one display list per plane geom, in geom order, from its size (and, for an
  // infinite plane, its material's texture repeat).
  int ia = 0, ib = 0;
  for (;;) {
    while (ia < a->ngeom && a->geom_type[ia] != mjGEOM_PLANE) ++ia;
    while (ib < b->ngeom && b->geom_type[ib] != mjGEOM_PLANE) ++ib;
    if (ia == a->ngeom || ib == b->ngeom) {
      if (ia != a->ngeom || ib != b->ngeom) return Differs("number of planes", why);
      break;
    }
    if (!SameArray(a->geom_size + 3 * ia, b->geom_size + 3 * ib, 3)) {
      return Differs("plane sizes", why);
    }
    const int ma = a->geom_matid[ia], mb = b->geom_matid[ib];
    if ((ma < 0) != (mb < 0) ||
        (ma >= 0 && !SameArray(a->mat_texrepeat + 2 * ma, b->mat_texrepeat + 2 * mb, 2))) {
      return Differs("plane materials", why);
    }
    ++ia;
    ++ib;
  }
  return true;
}

}  // namespace kinecal::render
