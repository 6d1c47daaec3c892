// The mold: coverage -> snow level set -> mesh.
//  1. each covered surface's closed snow prism (cover_mesh.h) becomes a level
//     set (the offset-surface union), remembering the closest prism triangle
//     per voxel for the output's snow_depth;
//  2. spheres on scattered points (radius point_radius * local depth, their
//     tops at the snow surface lifted by up to point_jitter * depth) are fused
//     in: rounded rims and a lumpy top;
//  3. the host is subtracted, so the snow sits on it and never inside;
//  4. smoothing (Gaussian, radius in metres), artist noise (fBm and Worley
//     clumps) displacing the level set, the host subtracted again;
//  5. volumeToMesh (with adaptivity); quads split along their shorter diagonal;
//     the result is closed, 2-manifold, and oriented outward.
#include "cover/cover_mesh.h"
#include "core/mesh.h"
#include "core/noise.h"
#include "core/rng.h"
#include "mold/vdb_grid.h"

#include <openvdb/tools/Composite.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <openvdb/util/NullInterrupter.h>

#include <tbb/parallel_for.h>

#include <cmath>

namespace snowfx::plugin::mold {
namespace {

// Sphere list for ParticlesToLevelSet.
struct Spheres {
    using PosType = openvdb::Vec3R;
    std::vector<openvdb::Vec3R> centre;
    std::vector<double> radius;
    size_t size() const { return centre.size(); }
    void getPos(size_t n, openvdb::Vec3R& p) const { p = centre[n]; }
    void getPosRad(size_t n, openvdb::Vec3R& p, openvdb::Real& r) const { p = centre[n], r = radius[n]; }
};

// OpenVDB interrupter backed by the host's cancel flag.
struct CancelInterrupter : openvdb::util::NullInterrupter {
    const Context* ctx = nullptr;
    bool cancelled = false;
    bool wasInterrupted(int = -1) override {
        if (!ctx || cancelled) return cancelled;
        try {
            ctx->check_cancel();
        } catch (const Cancelled&) {
            cancelled = true;
        }
        return cancelled;
    }
};

void check(const Context* ctx, const char* stage, double f) {
    if (!ctx) return;
    ctx->check_cancel();
    ctx->progress(stage, f);
}

}  // namespace

MoldResult build_mold(const cover::Coverage& cov, const std::vector<InputMesh>& meshes, const MoldSettings& s,
                      double cover_depth, const Context* ctx) {
    if (!(s.voxel_size > 0)) throw InvalidArgument("voxel_size: expected > 0, got " + std::to_string(s.voxel_size));
    ensure_openvdb();
    const double voxel = s.voxel_size;
    const double smoothing = s.smoothing > 0 ? s.smoothing : 0.25 * cover_depth;
    const int smooth_width = std::clamp(int(std::lround(smoothing / voxel)), 0, 8);
    double max_depth = 0;
    for (const auto& c : cov.surfaces)
        for (double t : c.thickness) max_depth = std::max(max_depth, t);
    // Narrow band wide enough for every later displacement of the surface.
    const float band = float(3 + smooth_width + std::ceil((s.noise_amplitude + s.clump_amplitude +
                                                            s.point_jitter * max_depth) / voxel));
    const float background = float(band * voxel);
    auto xform = voxel_transform(voxel);

    // 1. Snow prisms.
    check(ctx, "mold: level set", 0.0);
    openvdb::FloatGrid::Ptr snow = openvdb::FloatGrid::create(background);
    snow->setTransform(xform);
    snow->setGridClass(openvdb::GRID_LEVEL_SET);
    struct Prism { OutMesh mesh; openvdb::FloatGrid::Ptr grid; openvdb::Int32Grid::Ptr closest; };
    std::vector<Prism> prisms;
    const double min_thickness = 0.05 * voxel;
    for (const auto& c : cov.surfaces) {
        Prism p;
        p.mesh = cover::closed_cover_mesh(c, min_thickness);
        if (p.mesh.indices.empty()) continue;
        p.closest = openvdb::Int32Grid::create(-1);
        p.grid = mesh_level_set(p.mesh.positions, p.mesh.indices, voxel, band, true, p.closest.get());
        openvdb::FloatGrid::Ptr copy = p.grid->deepCopy();
        openvdb::tools::csgUnion(*snow, *copy);
        prisms.push_back(std::move(p));
        check(ctx, "mold: level set", 0.3 * double(prisms.size()) / double(cov.surfaces.size()));
    }

    // 2. Spheres on scattered points.
    double covered_area = 0;
    for (const auto& c : cov.surfaces)
        for (size_t f = 0; f + 2 < c.indices.size(); f += 3) {
            const uint32_t* t = &c.indices[f];
            if (c.thickness[t[0]] > min_thickness || c.thickness[t[1]] > min_thickness || c.thickness[t[2]] > min_thickness)
                covered_area += 0.5 * glm::length(glm::cross(c.positions[t[1]] - c.positions[t[0]],
                                                             c.positions[t[2]] - c.positions[t[0]]));
        }
    const double density = s.point_density > 0 ? s.point_density : 1.0 / (4 * voxel * voxel);
    const size_t count = s.points > 0 ? size_t(s.points) : size_t(std::llround(density * covered_area));
    MoldResult result;
    if (count > 0 && s.point_radius > 0) {
        auto pts = scatter_points(cov, count, s.seed, min_thickness);
        Spheres sph;
        for (size_t i = 0; i < pts.size(); ++i) {
            const SnowPoint& p = pts[i];
            core::Rng rng(s.seed, core::kStreamNoise, i);
            const double r = s.point_radius * p.thickness;
            const double top = p.thickness * (1.0 + s.point_jitter * rng.uniform_double());
            if (r < 1.5 * voxel) continue;  // below what the grid resolves
            glm::dvec3 c = glm::dvec3(p.position) + glm::dvec3(p.normal) * (top - r);
            sph.centre.emplace_back(c.x, c.y, c.z);
            sph.radius.push_back(r);
        }
        result.point_count = sph.size();
        if (sph.size() > 0) {
            openvdb::FloatGrid::Ptr balls = openvdb::FloatGrid::create(background);
            balls->setTransform(xform);
            balls->setGridClass(openvdb::GRID_LEVEL_SET);
            openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*balls);
            raster.setRmin(1.5);
            raster.rasterizeSpheres(sph);
            raster.finalize(true);
            openvdb::tools::csgUnion(*snow, *balls);
        }
    }
    check(ctx, "mold: host", 0.45);

    // 3. Minus the host.
    result.host = host_sdf(meshes, SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER, voxel, background);
    {
        openvdb::FloatGrid::Ptr host = result.host->impl().grid->deepCopy();
        openvdb::tools::csgDifference(*snow, *host);
    }
    check(ctx, "mold: smoothing", 0.6);

    // 4. Smoothing and artist noise.
    if (smooth_width > 0) {
        CancelInterrupter irq;
        irq.ctx = ctx;
        openvdb::tools::LevelSetFilter<openvdb::FloatGrid, openvdb::FloatGrid, CancelInterrupter> filter(*snow, &irq);
        filter.gaussian(smooth_width);
        if (irq.cancelled) throw Cancelled();
    }
    if (s.noise_amplitude > 0 || s.clump_amplitude > 0) {
        std::vector<openvdb::FloatTree::LeafNodeType*> leaves;
        snow->tree().getNodes(leaves);
        const uint64_t nseed = core::mix64(s.seed ^ 0x6e6f697365ull);
        tbb::parallel_for(size_t(0), leaves.size(), [&](size_t i) {
            for (auto it = leaves[i]->beginValueOn(); it; ++it) {
                openvdb::Vec3d w = xform->indexToWorld(it.getCoord());
                glm::vec3 p(float(w.x()), float(w.y()), float(w.z()));
                double d = 0;
                if (s.noise_amplitude > 0) d += s.noise_amplitude * core::fbm(p * float(s.noise_frequency), nseed);
                if (s.clump_amplitude > 0)
                    d += s.clump_amplitude * 2.0 * (0.5 - core::worley(p * float(s.clump_frequency), nseed + 1));
                it.setValue(float(it.getValue() - d));
            }
        });
    }
    {
        openvdb::FloatGrid::Ptr host = result.host->impl().grid->deepCopy();
        openvdb::tools::csgDifference(*snow, *host);
    }
    check(ctx, "mold: meshing", 0.8);

    // 5. Mesh.
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> tris;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(*snow, points, tris, quads, 0.0, s.adaptivity);
    OutMesh& out = result.mesh;
    out.name = "mold:snow";
    out.material = "snow";
    out.source_object = cov.surfaces.size() == 1 ? int32_t(cov.surfaces[0].object_id) : -1;
    out.positions.resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) out.positions[i] = {points[i].x(), points[i].y(), points[i].z()};
    out.indices.reserve(3 * tris.size() + 6 * quads.size());
    for (const auto& t : tris) out.indices.insert(out.indices.end(), {t[0], t[1], t[2]});
    for (const auto& q : quads) {
        const float d02 = glm::length(out.positions[q[0]] - out.positions[q[2]]);
        const float d13 = glm::length(out.positions[q[1]] - out.positions[q[3]]);
        if (d02 <= d13) out.indices.insert(out.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
        else out.indices.insert(out.indices.end(), {q[0], q[1], q[3], q[1], q[2], q[3]});
    }
    // OpenVDB's winding faces inward for a level set: make it outward.
    double vol = 0;
    for (size_t f = 0; f < out.indices.size(); f += 3) {
        glm::dvec3 a = out.positions[out.indices[f]], b = out.positions[out.indices[f + 1]], c = out.positions[out.indices[f + 2]];
        vol += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
    if (vol < 0) {
        for (size_t f = 0; f < out.indices.size(); f += 3) std::swap(out.indices[f + 1], out.indices[f + 2]);
        vol = -vol;
    }
    result.volume_m3 = vol;
    out.normals = core::vertex_normals(out.positions, out.indices);

    // snow_depth: the local depth of the prism closest to each vertex.
    std::vector<float> depth(out.positions.size(), 0.0f);
    tbb::parallel_for(size_t(0), out.positions.size(), [&](size_t v) {
        const openvdb::Vec3d w(out.positions[v].x, out.positions[v].y, out.positions[v].z);
        const openvdb::Coord ijk = openvdb::Coord::round(xform->worldToIndex(w));
        float best = std::numeric_limits<float>::max();
        for (const Prism& p : prisms) {
            const float dist = std::abs(p.grid->tree().getValue(ijk));
            const int32_t t = p.closest->tree().getValue(ijk);
            if (t < 0 || dist >= best || size_t(t) * 3 + 2 >= p.mesh.indices.size()) continue;
            best = dist;
            const auto& dd = p.mesh.attributes[0].data;
            const uint32_t* tri = &p.mesh.indices[size_t(t) * 3];
            depth[v] = (dd[tri[0]] + dd[tri[1]] + dd[tri[2]]) / 3.0f;
        }
    });
    out.attributes.push_back({"snow_depth", 1, std::move(depth)});

    auto impl = std::make_unique<Sdf::Impl>();
    impl->grid = snow;
    impl->band = background;
    result.snow = std::make_shared<Sdf>(std::move(impl));
    check(ctx, "mold", 1.0);
    return result;
}

}  // namespace snowfx::plugin::mold
