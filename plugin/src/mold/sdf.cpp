// Signed distance fields: the Sdf handle and the host's level set.
// Closed, consistently oriented meshes go through OpenVDB's signed
// meshToVolume. Open ones (a ground plane, a single-sided roof) have no inside,
// so their narrow band is signed by the side of the closest triangle: behind
// a face is "inside" within the band.
#include "core/mesh.h"
#include "mold/vdb_grid.h"

#include <openvdb/tools/Composite.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include <tbb/parallel_for.h>

#include <mutex>
#include <unordered_set>

namespace snowfx::plugin::mold {

void ensure_openvdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::math::Transform::Ptr voxel_transform(double voxel_size) {
    return openvdb::math::Transform::createLinearTransform(voxel_size);
}

Sdf::Sdf(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Sdf::~Sdf() = default;
double Sdf::voxel_size() const { return impl_->grid->voxelSize()[0]; }
double Sdf::band() const { return impl_->band; }

float Sdf::distance(const glm::vec3& p) const {
    openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> s(
        impl_->grid->getConstAccessor(), impl_->grid->transform());
    return s.wsSample(openvdb::Vec3d(p.x, p.y, p.z));
}

glm::vec3 Sdf::gradient(const glm::vec3& p) const {
    const float h = float(voxel_size());
    auto d = [&](glm::vec3 o) { return distance(p + o) - distance(p - o); };
    return glm::vec3(d({h, 0, 0}), d({0, h, 0}), d({0, 0, h})) / (2 * h);
}

void Sdf::bounds(glm::vec3& lo, glm::vec3& hi) const {
    openvdb::CoordBBox b = impl_->grid->evalActiveVoxelBoundingBox();
    openvdb::Vec3d a = impl_->grid->indexToWorld(b.min()), c = impl_->grid->indexToWorld(b.max());
    lo = {float(a.x()), float(a.y()), float(a.z())};
    hi = {float(c.x()), float(c.y()), float(c.z())};
}

namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
glm::dvec3 closest_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    glm::dvec3 bp = p - b;
    double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
    glm::dvec3 cp = p - c;
    double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

openvdb::FloatGrid::Ptr mesh_level_set(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                                       double voxel, float band_voxels, bool closed,
                                       openvdb::Int32Grid* closest_triangle) {
    ensure_openvdb();
    auto xform = voxel_transform(voxel);
    std::vector<openvdb::Vec3s> pts(positions.size());
    for (size_t i = 0; i < positions.size(); ++i) {
        openvdb::Vec3d q = xform->worldToIndex(openvdb::Vec3d(positions[i].x, positions[i].y, positions[i].z));
        pts[i] = openvdb::Vec3s(float(q.x()), float(q.y()), float(q.z()));
    }
    std::vector<openvdb::Vec3I> tris(indices.size() / 3);
    for (size_t f = 0; f < tris.size(); ++f) tris[f] = openvdb::Vec3I(indices[3 * f], indices[3 * f + 1], indices[3 * f + 2]);
    openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> mesh(pts, tris);
    openvdb::Int32Grid::Ptr own_index;
    if (!closed && !closest_triangle) own_index = openvdb::Int32Grid::create(0);
    openvdb::Int32Grid* index = closest_triangle ? closest_triangle : own_index.get();
    auto grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(
        mesh, *xform, band_voxels, band_voxels, closed ? 0 : int(openvdb::tools::UNSIGNED_DISTANCE_FIELD), index);
    if (!closed) {
        // Sign the unsigned band by the side of the closest triangle.
        using LeafRange = openvdb::FloatTree::LeafNodeType;
        std::vector<LeafRange*> leaves;
        grid->tree().getNodes(leaves);
        tbb::parallel_for(size_t(0), leaves.size(), [&](size_t i) {
            auto ia = index->getConstAccessor();
            for (auto it = leaves[i]->beginValueOn(); it; ++it) {
                int32_t t = ia.getValue(it.getCoord());
                if (t < 0 || size_t(t) >= tris.size()) continue;
                openvdb::Vec3d w = xform->indexToWorld(it.getCoord());
                glm::dvec3 p(w.x(), w.y(), w.z());
                glm::dvec3 a = positions[tris[t][0]], b = positions[tris[t][1]], c = positions[tris[t][2]];
                glm::dvec3 n = glm::cross(b - a, c - a);
                if (glm::dot(p - closest_on_triangle(p, a, b, c), n) < 0) it.setValue(-it.getValue());
            }
        });
        grid->setGridClass(openvdb::GRID_LEVEL_SET);
    }
    grid->setTransform(xform);
    return grid;
}

namespace {

// Leaf-node cells (8^3 voxels) holding active voxels of a grid.
struct LeafCells {
    std::unordered_set<uint64_t> cells;
    openvdb::CoordBBox bounds;  // in cells
    static uint64_t key(int x, int y, int z) {
        return (uint64_t(uint32_t(x) & 0x1fffff) << 42) | (uint64_t(uint32_t(y) & 0x1fffff) << 21) | (uint32_t(z) & 0x1fffff);
    }
    explicit LeafCells(const openvdb::FloatGrid& g) {
        for (auto it = g.tree().cbeginLeaf(); it; ++it) {
            const openvdb::Coord c = it->origin() >> 3;
            cells.insert(key(c.x(), c.y(), c.z()));
            bounds.expand(c);
        }
    }
    // Any active cell within `margin` cells of the index-space box [lo, hi]?
    // Boxes spanning more than max_cells are kept (answered true).
    bool near(const openvdb::Vec3d& lo, const openvdb::Vec3d& hi, int margin, size_t max_cells = 1 << 20) const {
        if (cells.empty()) return false;
        openvdb::Coord a = openvdb::Coord::floor(lo) >> 3, b = openvdb::Coord::floor(hi) >> 3;
        a -= openvdb::Coord(margin), b += openvdb::Coord(margin);
        a.maxComponent(bounds.min()), b.minComponent(bounds.max());
        if (a.x() > b.x() || a.y() > b.y() || a.z() > b.z()) return false;
        const double n = double(b.x() - a.x() + 1) * double(b.y() - a.y() + 1) * double(b.z() - a.z() + 1);
        if (n > double(max_cells)) return true;
        for (int x = a.x(); x <= b.x(); ++x)
            for (int y = a.y(); y <= b.y(); ++y)
                for (int z = a.z(); z <= b.z(); ++z)
                    if (cells.count(key(x, y, z))) return true;
        return false;
    }
};

std::shared_ptr<const Sdf> host_level_set(const std::vector<InputMesh>& meshes, uint32_t flag_mask, double voxel_size,
                                          double band_m, const openvdb::FloatGrid* near) {
    if (!(voxel_size > 0)) throw InvalidArgument("voxel_size: expected > 0, got " + std::to_string(voxel_size));
    ensure_openvdb();
    const float band_vox = float(std::max(3.0, std::ceil(band_m / voxel_size - 1e-6)));
    std::unique_ptr<LeafCells> cells;
    if (near) cells = std::make_unique<LeafCells>(*near);
    const int margin = int(std::ceil(band_vox / 8.0)) + 1;
    auto xform = voxel_transform(voxel_size);
    auto index_box = [&](const glm::vec3* p, size_t n, openvdb::Vec3d& lo, openvdb::Vec3d& hi) {
        lo = openvdb::Vec3d(1e300), hi = openvdb::Vec3d(-1e300);
        for (size_t i = 0; i < n; ++i) {
            const openvdb::Vec3d q = xform->worldToIndex(openvdb::Vec3d(p[i].x, p[i].y, p[i].z));
            lo = openvdb::math::minComponent(lo, q), hi = openvdb::math::maxComponent(hi, q);
        }
    };
    openvdb::FloatGrid::Ptr all;
    for (const auto& m : meshes) {
        if (!(m.flags & flag_mask) || m.indices.empty()) continue;
        openvdb::Vec3d lo, hi;
        if (cells) {
            index_box(m.positions.data(), m.positions.size(), lo, hi);
            if (!cells->near(lo, hi, margin, size_t(-1))) continue;  // nowhere near the snow
        }
        core::TriMesh tm;
        tm.positions = m.positions;
        tm.indices = m.indices;
        core::weld_exact(tm);
        auto r = core::check_closed_mesh(tm.positions, tm.indices);
        const bool closed = r.watertight() && r.oriented() && r.volume > 0;
        if (cells && !closed) {
            // An open mesh (a ground, a terrain) has no inside to keep consistent:
            // keep only its triangles near the snow, split small enough to tell.
            core::subdivide_to_edge_length(tm, float(32 * voxel_size), 8000000);
            std::vector<uint32_t> kept;
            for (size_t f = 0; f + 2 < tm.indices.size(); f += 3) {
                const glm::vec3 t[3] = {tm.positions[tm.indices[f]], tm.positions[tm.indices[f + 1]],
                                        tm.positions[tm.indices[f + 2]]};
                index_box(t, 3, lo, hi);
                if (cells->near(lo, hi, margin)) kept.insert(kept.end(), {tm.indices[f], tm.indices[f + 1], tm.indices[f + 2]});
            }
            tm.indices.swap(kept);
            if (tm.indices.empty()) continue;
        }
        auto g = mesh_level_set(tm.positions, tm.indices, voxel_size, band_vox, closed, nullptr);
        if (!all) all = g;
        else openvdb::tools::csgUnion(*all, *g);
    }
    if (!all) {
        all = openvdb::FloatGrid::create(float(band_vox * voxel_size));
        all->setTransform(voxel_transform(voxel_size));
        all->setGridClass(openvdb::GRID_LEVEL_SET);
    }
    auto impl = std::make_unique<Sdf::Impl>();
    impl->grid = all;
    impl->band = band_vox * voxel_size;
    return std::make_shared<Sdf>(std::move(impl));
}

}  // namespace

std::shared_ptr<const Sdf> host_sdf(const std::vector<InputMesh>& meshes, uint32_t flag_mask, double voxel_size,
                                    double band_m) {
    return host_level_set(meshes, flag_mask, voxel_size, band_m, nullptr);
}

std::shared_ptr<const Sdf> host_sdf_near(const std::vector<InputMesh>& meshes, uint32_t flag_mask, double voxel_size,
                                         double band_m, const openvdb::FloatGrid& near) {
    return host_level_set(meshes, flag_mask, voxel_size, band_m, &near);
}

}  // namespace snowfx::plugin::mold
