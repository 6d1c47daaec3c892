// A conservative occupancy grid of triangles around one walking object (a
// static snow mesh): one bit per cell, set when a triangle may touch the
// cell. The renderer keeps two per walking mesh: one of the opaque hosts the
// snow lies on, one of the snow's own boundary. A walk step whose query
// segment lies in cells no triangle of a grid touches cannot cross those
// triangles, so the Embree query it would ask of them (RenderGeometry::
// contact for the hosts, the walk scene for the boundary) is skipped: its
// answer, "nothing", is known. The walk is unchanged, bit for bit
// (docs/walk-speed.md, "Occupancy grids").
//
// Conservative by construction: a cell is marked when the triangle's
// bounding box and its plane both reach the cell grown by `margin` (both are
// necessary conditions of the triangle meeting it), and the margin covers
// the float rounding of the queries' origins and of the vertices.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace snowfx::render {

class OccupancyGrid {
public:
    // The grid over [lo, hi] (the walking object's world bounds, grown a
    // little), with at most about `max_cells` cells.
    OccupancyGrid(const glm::dvec3& lo, const glm::dvec3& hi, uint64_t max_cells = uint64_t(1) << 26);
    // Marks the cells host triangle (a, b, c) (world space) may touch.
    void add_triangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);
    // True when the segment o + t d, t in [0, tmax], lies in cells without a
    // host (so a host query along it finds nothing). False when unknown.
    bool segment_free(const glm::dvec3& o, const glm::dvec3& d, double tmax) const {
        if (!(tmax >= 0 && tmax < 1e20)) return false;
        const glm::dvec3 e = o + tmax * d;
        const glm::dvec3 a = (glm::min(o, e) - lo_) * inv_h_, b = (glm::max(o, e) - lo_) * inv_h_;
        if (!(a.x >= 0 && a.y >= 0 && a.z >= 0 && b.x < dims_d_.x && b.y < dims_d_.y && b.z < dims_d_.z)) return false;
        const int x0 = int(a.x), y0 = int(a.y), z0 = int(a.z), x1 = int(b.x), y1 = int(b.y), z1 = int(b.z);
        if (x1 - x0 > 1 || y1 - y0 > 1 || z1 - z0 > 1) return false;
        for (int z = z0; z <= z1; ++z)
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x)
                    if (blocked(x, y, z)) return false;
        return true;
    }
    double cell_size() const { return h_; }
    glm::ivec3 dims() const { return dims_; }
    double blocked_fraction() const;

private:
    // Cells are stored in 4 x 4 x 4 bricks, one 64-bit word each: the few
    // neighbouring cells a step looks up are mostly in one word.
    uint64_t word(int x, int y, int z) const {
        return (uint64_t(z >> 2) * uint64_t(bricks_.y) + uint64_t(y >> 2)) * uint64_t(bricks_.x) + uint64_t(x >> 2);
    }
    static int bit(int x, int y, int z) { return ((z & 3) << 4) | ((y & 3) << 2) | (x & 3); }
    bool blocked(int x, int y, int z) const { return (bits_[word(x, y, z)] >> bit(x, y, z)) & 1u; }
    void mark(int x, int y, int z) { bits_[word(x, y, z)] |= uint64_t(1) << bit(x, y, z); }

    glm::dvec3 lo_{0.0};
    double h_ = 1, inv_h_ = 1, margin_ = 0;
    glm::ivec3 dims_{1}, bricks_{1};
    glm::dvec3 dims_d_{1.0};
    std::vector<uint64_t> bits_;
};

// Whether RenderGeometry builds the grids (default on; tests and
// bench_snow turn it off to compare walks with and without them).
void set_walk_grids_enabled(bool on);
bool walk_grids_enabled();

// Queries the walks asked of their hosts and of their own boundary, and how
// many of each a grid skipped (summed per walk; for tests and benchmarks).
struct GridCounts { uint64_t host_asked = 0, host_skipped = 0, own_asked = 0, own_skipped = 0; };
void add_walk_grid_counts(const GridCounts& c);
GridCounts walk_grid_counts();
void reset_walk_grid_counts();

}  // namespace snowfx::render
