// Whether two render models need the same MuJoCo render context (mjrContext). The context holds
// what mjr_makeContext uploads from a model: textures, the display lists of plane grids, meshes,
// height fields and skins, the builtin shapes at the model's tessellation, the offscreen and
// shadow buffers at the model's sizes, and a few values copied from m->vis and m->stat.extent
// (line width, shadow clip and scale, fog). Everything else (bodies, geom poses and colours,
// materials, lights) is read from the scene at each mjr_render, so a context made for one model
// draws another exactly as its own would when this says the two agree.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

namespace kinecal::render {

/// True when a context made for `a` is the one mjr_makeContext would make for `b`. Models with
/// meshes, height fields or skins are never said to agree (their data is not compared).
/// m->vis.global.fovy is not compared: it is not part of the context (CellRenderer sets it per
/// camera). On false, `why` (if given) says what differs.
bool SameGlResources(const mjModel* a, const mjModel* b, std::string* why = nullptr);

}  // namespace kinecal::render
