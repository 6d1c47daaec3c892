// Oriented discs as Embree geometry (RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT,
// one vertex and normal buffer per motion step) and their hits: the cheap
// primitive small particles become away from the camera (particle_lod.h).
// A hit's position is re-projected onto the disc's plane at the ray's time
// (centre and normal interpolated linearly between steps, as Embree does),
// its normal is the disc's, its error bound covers the plane's rounding.
#pragma once

#include "render/geometry/hit.h"
#include "scene/geometry.h"

#include <embree3/rtcore.h>

namespace snowfx::render {

// A committed geometry (the caller attaches and releases it). Throws on bad sizes.
RTCGeometry make_disc_points(RTCDevice device, const DiscSet& discs);

// The disc `prim` of `discs` at `time` (shutter fraction): centre, radius, unit normal.
void disc_at(const DiscSet& discs, uint32_t prim, float time, glm::vec3* centre, float* radius, glm::vec3* normal);

// Fills p, p_error, ng, ns, uv, prim_id (mesh = nullptr) of a hit at distance t along `ray`.
void disc_hit(const DiscSet& discs, uint32_t prim, const Ray& ray, float t, SurfaceHit* hit);

}  // namespace snowfx::render
