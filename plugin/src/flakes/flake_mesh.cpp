#include "flakes/flake_mesh.h"

#include "abi/generator.h"
#include "flakes/planar_mesh.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace snowfx::plugin::flakes {

void validate(const FlakeMeshParams& p) {
    if (!(p.diameter > 0)) throw InvalidArgument("diameter: expected > 0 m, got " + std::to_string(p.diameter));
    if (!(p.aspect >= 2)) throw InvalidArgument("aspect: expected diameter/thickness >= 2, got " + std::to_string(p.aspect));
    if (p.triangle_budget < 100)
        throw InvalidArgument("triangle_budget: expected >= 100, got " + std::to_string(p.triangle_budget));
}

FlakeMesh mesh_flake(const FlakeField& field, const FlakeMeshParams& p) {
    validate(p);
    return mesh_flake(FlakeRaster(field, p.relief), p);
}

// The flake is exactly 12-fold symmetric (the growth computes one wedge),
// so its outline is contoured and simplified on the 30° wedge and unfolded
// (planar_mesh.h): 1/12 of the work, and a mesh as symmetric as the crystal.
// A budget too small for 12 simplified wedges is met by simplifying the
// unfolded mesh further.
FlakeMesh mesh_flake(const FlakeRaster& source, const FlakeMeshParams& p) {
    validate(p);
    PlanarMesh wedge = contour_ice_wedge(source);
    FlakeMesh out;
    out.contour_triangles = 12 * solid_triangle_count(wedge);
    double extent = 0;
    for (auto& v : wedge.xy) extent = std::max(extent, glm::length(v));
    if (extent <= 0) extent = 0.5;  // a single seed cell
    const double cell = p.diameter / (2.0 * extent);
    const double half_thickness = 0.5 * p.diameter / p.aspect;  // m, at relief 1
    // Heights enter the quadrics in cell units, like x and y.
    const double height_scale = half_thickness / cell;
    const int64_t wedge_budget = p.triangle_budget / 12;
    simplify(wedge, wedge_budget, height_scale);
    std::unique_ptr<FlakeRaster> filled;  // a copy, once holes must go
    const int holes = solid_triangle_count(wedge) > wedge_budget ? source.hole_count() : 0;
    for (int size = 2; solid_triangle_count(wedge) > wedge_budget && out.holes_filled < holes; size *= 2) {
        if (!filled) filled = std::make_unique<FlakeRaster>(source);
        FlakeRaster& raster = *filled;
        out.holes_filled = raster.fill_holes_smaller_than(size);
        wedge = contour_ice_wedge(raster);
        simplify(wedge, wedge_budget, height_scale);
    }
    PlanarMesh m = unfold_wedge(wedge);
    simplify(m, p.triangle_budget, height_scale);  // only when 12 wedges do not fit
    out.cell_size = cell;

    const uint32_t nv = uint32_t(m.xy.size());
    out.positions.resize(2 * size_t(nv));
    for (uint32_t i = 0; i < nv; ++i) {
        const float x = float(m.xy[i].x * cell), y = float(m.xy[i].y * cell);
        const float h = float(m.height[i] * half_thickness);
        out.positions[i] = {x, y, h};         // top
        out.positions[nv + i] = {x, y, -h};   // bottom
    }
    for (auto& t : m.triangles) {
        out.indices.insert(out.indices.end(), {t[0], t[1], t[2]});
        out.indices.insert(out.indices.end(), {nv + t[0], nv + t[2], nv + t[1]});
    }
    // Side walls, outward: region on the left of a → b, so the wall faces right.
    for (auto& e : m.boundary_edges()) {
        const uint32_t ta = e[0], tb = e[1], ba = nv + e[0], bb = nv + e[1];
        out.indices.insert(out.indices.end(), {ta, ba, bb, ta, bb, tb});
    }
    return out;
}

}  // namespace snowfx::plugin::flakes
