// Procedural objects of scene files, tessellated into triangle meshes in
// object space (Y up, centred on the origin; the plane and terrain lie at y=0).
//
//   plane    width, depth (m), segments            flat, facing +Y
//   box      size [x, y, z] (m)                     flat-shaded, 24 vertices
//   sphere   radius (m), segments, rings            UV sphere
//   cylinder radius, height (m), top_scale, segments, caps, smooth
//            top_scale 0 gives a cone; segments 4 a pyramid (rotate 45 deg)
//   terrain  width, depth, resolution, height (m), frequency (1/m), octaves,
//            lacunarity, gain, seed; color_a, color_b, color_frequency,
//            color_octaves: the per-vertex "color" attribute is a second,
//            independent fBm (its own octaves and seed) so hue is not tied to
//            altitude (the seed paper's terrain).
#pragma once

#include "scene/geometry.h"
#include "scene/param_table.h"

#include <string>
#include <vector>

namespace snowfx {

std::vector<std::string> primitive_kinds();
const ParamTable* primitive_params(const std::string& kind);  // nullptr: not a primitive
TriangleMesh make_primitive(const std::string& kind, const ParamSet& params);

// What make_primitive will make (upper bounds), to estimate its memory first.
struct PrimitiveSize { double vertices = 0, triangles = 0, floats_per_vertex = 8; };
PrimitiveSize primitive_size(const std::string& kind, const ParamSet& params);

}  // namespace snowfx
