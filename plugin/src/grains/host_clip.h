// Cutting the host down to the part grains can reach.
//
// The host's level set only matters near the snow: grains start inside the
// snow volume and are dropped once they leave the host's box. A scene's
// ground plane (every visible object is an occluder by default) is far
// larger: a 14 m x 14 m plane at a 2.5 mm voxel is 31 million voxels per
// layer of the narrow band, and OpenVDB's meshToVolume on it grew past 7 GB.
// Clipping such meshes to the snow's box (plus a margin) in x and z keeps
// the band's size proportional to the area the grains can reach.
#pragma once

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::grains {

// Appends the triangles (pos, idx) clipped to the vertical prism
// lo.x <= x <= hi.x, lo.z <= z <= hi.z (y is not clipped) to (out_pos,
// out_idx). Triangles inside are copied, those outside dropped, those
// crossing the sides cut (Sutherland-Hodgman) and fanned into triangles.
// A closed mesh that crosses the sides is left open there: clip only meshes
// whose cut lies away from the grains (the margin).
void clip_to_columns(const std::vector<glm::vec3>& pos, const std::vector<uint32_t>& idx, const glm::vec2& lo,
                     const glm::vec2& hi, std::vector<glm::vec3>& out_pos, std::vector<uint32_t>& out_idx);

}  // namespace snowfx::plugin::grains
