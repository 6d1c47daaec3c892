#include "render/geometry/occupancy_grid.h"

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>

namespace snowfx::render {
namespace {

std::atomic<bool> g_enabled{true};
std::atomic<uint64_t> g_counts[4];

double max_abs(const glm::dvec3& p) { return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}); }

}  // namespace

void set_walk_grids_enabled(bool on) { g_enabled = on; }
bool walk_grids_enabled() { return g_enabled; }
void add_walk_grid_counts(const GridCounts& c) {
    const uint64_t v[4] = {c.host_asked, c.host_skipped, c.own_asked, c.own_skipped};
    for (int i = 0; i < 4; ++i)
        if (v[i]) g_counts[i].fetch_add(v[i], std::memory_order_relaxed);
}
GridCounts walk_grid_counts() { return {g_counts[0].load(), g_counts[1].load(), g_counts[2].load(), g_counts[3].load()}; }
void reset_walk_grid_counts() {
    for (auto& c : g_counts) c = 0;
}

OccupancyGrid::OccupancyGrid(const glm::dvec3& lo, const glm::dvec3& hi, uint64_t max_cells) {
    const glm::dvec3 size = glm::max(hi - lo, glm::dvec3(0.0));
    const double longest = std::max({size.x, size.y, size.z, 1e-9});
    // Cubic cells: as many as the budget allows, at most 4096 along an axis.
    const double volume = std::max(size.x, longest / 4096) * std::max(size.y, longest / 4096) *
                          std::max(size.z, longest / 4096);
    h_ = std::max(std::cbrt(volume / double(max_cells)), longest / 4096);
    inv_h_ = 1 / h_;
    lo_ = lo;
    for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, int(std::ceil(size[a] * inv_h_)));
    dims_d_ = glm::dvec3(dims_);
    // The host query runs in float world space: its origin is rounded by
    // half a float step of the coordinates (and stepped back two, which the
    // queried segment includes), the hosts' vertices are floats; 16 float
    // steps of the largest coordinate cover that with room.
    margin_ = 16 * double(FLT_EPSILON) * std::max(max_abs(lo), max_abs(hi));
    bricks_ = (dims_ + 3) / 4;
    bits_.assign(uint64_t(bricks_.x) * uint64_t(bricks_.y) * uint64_t(bricks_.z), 0);
}

void OccupancyGrid::add_triangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 blo = glm::min(a, glm::min(b, c)) - margin_, bhi = glm::max(a, glm::max(b, c)) + margin_;
    const glm::dvec3 fa = (blo - lo_) * inv_h_, fb = (bhi - lo_) * inv_h_;
    if (fb.x < 0 || fb.y < 0 || fb.z < 0 || fa.x >= dims_d_.x || fa.y >= dims_d_.y || fa.z >= dims_d_.z) return;
    glm::ivec3 i0, i1;
    for (int k = 0; k < 3; ++k) {
        i0[k] = int(std::clamp(std::floor(fa[k]), 0.0, dims_d_[k] - 1));
        i1[k] = int(std::clamp(std::floor(fb[k]), 0.0, dims_d_[k] - 1));
    }
    // The plane test: the cell (grown by the margin) is kept when its
    // projection on the normal reaches the triangle's plane.
    const glm::dvec3 nrm = glm::cross(b - a, c - a);
    const double nlen = std::abs(nrm.x) + std::abs(nrm.y) + std::abs(nrm.z);
    const bool small = (i1.x - i0.x) + (i1.y - i0.y) + (i1.z - i0.z) <= 3;
    const double half = 0.5 * h_ + margin_;
    for (int z = i0.z; z <= i1.z; ++z)
        for (int y = i0.y; y <= i1.y; ++y)
            for (int x = i0.x; x <= i1.x; ++x) {
                if (!small && nlen > 0) {
                    const glm::dvec3 centre = lo_ + (glm::dvec3(x, y, z) + 0.5) * h_;
                    // Rounding of the test itself: a relative 1e-9 of the terms.
                    const double dist = std::abs(glm::dot(nrm, centre - a));
                    if (dist > half * nlen * (1 + 1e-9) + 1e-9 * nlen * max_abs(centre - a)) continue;
                }
                mark(x, y, z);
            }
}

double OccupancyGrid::blocked_fraction() const {
    uint64_t set = 0;
    for (uint64_t w : bits_) set += uint64_t(__builtin_popcountll(w));
    return double(set) / (double(dims_.x) * dims_.y * dims_.z);
}

}  // namespace snowfx::render

// ---- the grids of a frame ------------------------------------------------

#include "render/geometry/embree_scene.h"

namespace snowfx::render {

void RenderGeometry::build_walk_grids() {
    // Only static meshes are rasterised as hosts; any other host (moving,
    // instanced, points) leaves the walks without a host grid: all their
    // host queries are asked.
    bool hosts_static = true;
    for (const RenderObject& o : objects_)
        if (!o.walks && !(o.kind == RenderObject::Kind::Mesh && o.motion.empty())) hosts_static = false;
    for (RenderObject& w : objects_) {
        if (!w.walks || w.kind != RenderObject::Kind::Mesh || !w.motion.empty() || w.hit_triangles.empty()) continue;
        glm::dvec3 lo(1e300), hi(-1e300);
        for (const glm::vec3& p : w.world_positions) lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
        // Walks stay inside the mesh, up to the roundings of their steps.
        const glm::dvec3 pad(1e-3 * std::max(double(w.extent), 1e-6));
        auto own = std::make_shared<OccupancyGrid>(lo - pad, hi + pad);
        for (const HitTriangle& t : w.hit_triangles) own->add_triangle(glm::dvec3(t.p0), glm::dvec3(t.p1), glm::dvec3(t.p2));
        w.own_grid = std::move(own);
        if (!hosts_static) continue;
        auto hosts = std::make_shared<OccupancyGrid>(lo - pad, hi + pad);
        for (const RenderObject& h : objects_) {
            if (h.walks) continue;
            for (const HitTriangle& t : h.hit_triangles)
                hosts->add_triangle(glm::dvec3(t.p0), glm::dvec3(t.p1), glm::dvec3(t.p2));
        }
        w.host_grid = std::move(hosts);
    }
}

}  // namespace snowfx::render
