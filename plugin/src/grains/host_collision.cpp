// Host signed distance fields: analytic shapes and an OpenVDB level set.
#include "grains/host_collision_vdb.h"

#include <openvdb/tools/MeshToVolume.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include "abi/generator.h"

namespace snowfx::plugin::grains {

// ---- plane -----------------------------------------------------------------
PlaneSdf::PlaneSdf(const glm::vec3& normal, float offset) : n_(glm::normalize(normal)), offset_(offset) {}

float PlaneSdf::distance(const glm::vec3& p) const { return glm::dot(n_, p) - offset_; }

// ---- box -------------------------------------------------------------------
BoxSdf::BoxSdf(const glm::vec3& center, const glm::vec3& half_extent) : c_(center), h_(half_extent) {}

float BoxSdf::distance(const glm::vec3& p) const {
    glm::vec3 q = glm::abs(p - c_) - h_;
    float outside = glm::length(glm::max(q, glm::vec3(0.0f)));
    float inside = std::min(std::max(q.x, std::max(q.y, q.z)), 0.0f);
    return outside + inside;
}

glm::vec3 BoxSdf::normal(const glm::vec3& p) const {
    glm::vec3 d = p - c_;
    glm::vec3 q = glm::abs(d) - h_;
    glm::vec3 s(d.x < 0 ? -1.0f : 1.0f, d.y < 0 ? -1.0f : 1.0f, d.z < 0 ? -1.0f : 1.0f);
    if (q.x > 0 || q.y > 0 || q.z > 0) {  // outside: direction from the closest point
        glm::vec3 o = glm::max(q, glm::vec3(0.0f)) * s;
        return glm::normalize(o);
    }
    // Inside: push out through the nearest face.
    if (q.x >= q.y && q.x >= q.z) return {s.x, 0, 0};
    if (q.y >= q.z) return {0, s.y, 0};
    return {0, 0, s.z};
}

// ---- union -----------------------------------------------------------------
UnionSdf::UnionSdf(std::vector<std::shared_ptr<const HostSdf>> parts) : parts_(std::move(parts)) {}

float UnionSdf::distance(const glm::vec3& p) const {
    float d = std::numeric_limits<float>::max();
    for (auto& s : parts_) d = std::min(d, s->distance(p));
    return d;
}

glm::vec3 UnionSdf::normal(const glm::vec3& p) const {
    float best = std::numeric_limits<float>::max();
    const HostSdf* nearest = nullptr;
    for (auto& s : parts_) {
        float d = s->distance(p);
        if (d < best) best = d, nearest = s.get();
    }
    return nearest ? nearest->normal(p) : glm::vec3(0.0f);
}

// ---- OpenVDB level set -----------------------------------------------------
LevelSetSdf::Impl::Impl(openvdb::FloatGrid::ConstPtr g) : grid(std::move(g)) {
    voxel = float(grid->voxelSize()[0]);
    band = grid->background();
    openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
    if (box.empty()) {
        lo = hi = glm::vec3(0.0f);
        return;
    }
    openvdb::Vec3d a = grid->indexToWorld(box.min()), b = grid->indexToWorld(box.max());
    lo = glm::vec3(float(std::min(a.x(), b.x())), float(std::min(a.y(), b.y())), float(std::min(a.z(), b.z())));
    hi = glm::vec3(float(std::max(a.x(), b.x())), float(std::max(a.y(), b.y())), float(std::max(a.z(), b.z())));
}

static openvdb::FloatGrid::ConstPtr mesh_level_set(const std::vector<glm::vec3>& positions,
                                                   const std::vector<uint32_t>& indices, float voxel_size,
                                                   float half_width_voxels) {
    if (!(voxel_size > 0) || !std::isfinite(voxel_size))
        throw plugin::InvalidArgument("voxel_size: expected > 0");
    if (!(half_width_voxels >= 3)) throw plugin::InvalidArgument("half_width_voxels: expected >= 3");
    if (indices.size() % 3 != 0) throw plugin::InvalidArgument("indices: expected a multiple of 3");
    openvdb::initialize();
    auto xform = openvdb::math::Transform::createLinearTransform(voxel_size);
    std::vector<openvdb::Vec3s> pts;
    pts.reserve(positions.size());
    for (auto& p : positions) pts.push_back(xform->worldToIndex(openvdb::Vec3d(p.x, p.y, p.z)));
    std::vector<openvdb::Vec3I> tris;
    tris.reserve(indices.size() / 3);
    for (size_t i = 0; i + 2 < indices.size(); i += 3) {
        if (indices[i] >= positions.size() || indices[i + 1] >= positions.size() || indices[i + 2] >= positions.size())
            throw plugin::InvalidArgument("indices: vertex index out of range");
        tris.emplace_back(indices[i], indices[i + 1], indices[i + 2]);
    }
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> mesh(pts, tris);
    auto grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(mesh, *xform, half_width_voxels,
                                                                 half_width_voxels);
    return grid;
}

LevelSetSdf::LevelSetSdf(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                         float voxel_size, float half_width_voxels)
    : impl_(std::make_unique<Impl>(mesh_level_set(positions, indices, voxel_size, half_width_voxels))) {}

LevelSetSdf::LevelSetSdf(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LevelSetSdf::~LevelSetSdf() = default;

float LevelSetSdf::voxel_size() const { return impl_->voxel; }
float LevelSetSdf::band_width() const { return impl_->band; }
void LevelSetSdf::bounds(glm::vec3& lo, glm::vec3& hi) const { lo = impl_->lo, hi = impl_->hi; }

// An unsafe (unregistered) accessor per query: registering a safe accessor
// takes a lock in the tree, which would serialise the worker threads. The
// eight voxels of the trilinear cell give the distance and its gradient.
static float trilinear(const LevelSetSdf::Impl& impl, const glm::vec3& p, glm::vec3* gradient) {
    auto acc = impl.grid->getConstUnsafeAccessor();
    const openvdb::Vec3d c = impl.grid->worldToIndex(openvdb::Vec3d(p.x, p.y, p.z));
    const openvdb::Coord o(int(std::floor(c.x())), int(std::floor(c.y())), int(std::floor(c.z())));
    const float fx = float(c.x() - o.x()), fy = float(c.y() - o.y()), fz = float(c.z() - o.z());
    float v[2][2][2];
    // The cell's eight voxels usually lie in one leaf (8^3 voxels): one
    // descent of the tree finds it and the values are read from its buffer,
    // the same values getValue returns (a leaf stores every voxel, active or
    // not). Else (a leaf's edge, a tile or the background) one getValue each.
    using Leaf = openvdb::FloatGrid::TreeType::LeafNodeType;
    constexpr int kEdge = int(Leaf::DIM) - 1;
    const Leaf* leaf = (o.x() & kEdge) < kEdge && (o.y() & kEdge) < kEdge && (o.z() & kEdge) < kEdge
                           ? acc.probeConstLeaf(o)
                           : nullptr;
    if (leaf) {
        const openvdb::Index at = Leaf::coordToOffset(o);
        for (int dx = 0; dx < 2; ++dx)
            for (int dy = 0; dy < 2; ++dy)
                for (int dz = 0; dz < 2; ++dz)
                    v[dx][dy][dz] = leaf->getValue(at + (openvdb::Index(dx) << (2 * Leaf::LOG2DIM)) +
                                                   (openvdb::Index(dy) << Leaf::LOG2DIM) + openvdb::Index(dz));
    } else {
        for (int dx = 0; dx < 2; ++dx)
            for (int dy = 0; dy < 2; ++dy)
                for (int dz = 0; dz < 2; ++dz) v[dx][dy][dz] = acc.getValue(o.offsetBy(dx, dy, dz));
    }
    auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
    // Along z, then y, then x.
    float e[2][2];
    for (int dx = 0; dx < 2; ++dx)
        for (int dy = 0; dy < 2; ++dy) e[dx][dy] = lerp(v[dx][dy][0], v[dx][dy][1], fz);
    const float f0 = lerp(e[0][0], e[0][1], fy), f1 = lerp(e[1][0], e[1][1], fy);
    if (gradient) {
        float gz[2][2];
        for (int dx = 0; dx < 2; ++dx)
            for (int dy = 0; dy < 2; ++dy) gz[dx][dy] = v[dx][dy][1] - v[dx][dy][0];
        *gradient = glm::vec3(f1 - f0, lerp(e[0][1] - e[0][0], e[1][1] - e[1][0], fx),
                              lerp(lerp(gz[0][0], gz[0][1], fy), lerp(gz[1][0], gz[1][1], fy), fx));
    }
    return lerp(f0, f1, fx);
}

static glm::vec3 unit_or_zero(const glm::vec3& g) {
    const float len = glm::length(g);
    return len > 1e-12f ? g / len : glm::vec3(0.0f);
}

float LevelSetSdf::distance(const glm::vec3& p) const { return trilinear(*impl_, p, nullptr); }

glm::vec3 LevelSetSdf::normal(const glm::vec3& p) const {
    glm::vec3 g;
    trilinear(*impl_, p, &g);
    return unit_or_zero(g);  // index and world axes differ by a uniform scale
}

float LevelSetSdf::distance_and_normal(const glm::vec3& p, glm::vec3& n) const {
    glm::vec3 g;
    const float d = trilinear(*impl_, p, &g);
    n = unit_or_zero(g);
    return d;
}

}  // namespace snowfx::plugin::grains
