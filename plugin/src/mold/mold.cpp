// The mold: coverage -> snow level set -> mesh.
//  1. each covered surface's closed snow prism (cover_mesh.h) becomes a level
//     set (the offset-surface union); beside it a small grid keeps, per band
//     voxel, the distance to the nearest prism and that prism's local depth
//     (the output's snow_depth);
//  2. spheres on scattered points (radius point_radius * local depth, their
//     tops at the snow surface lifted by up to point_jitter * depth) are fused
//     in: rounded rims and a lumpy top;
//  3. smoothing (Gaussian, radius in metres) while the prisms still reach
//     below the host surface (so a layer thinner than the filter survives),
//     then the host is subtracted, so the snow sits on it and never inside;
//  4. artist noise (fBm and Worley clumps) displacing the level set, the
//     host subtracted again;
//  5. volumeToMesh (with adaptivity); quads split along their shorter diagonal;
//     the result is closed, 2-manifold, and oriented outward.
//
// Cost. Every grid is a narrow band, so memory and time scale with the snow
// and host surface area / voxel^2 times the band, never with the volume. The
// band depends only on the smoothing and the noise amplitudes (the spheres are
// their own level set: a union needs no wider band). The default sphere count
// follows the sphere size, not the voxel, so finer voxels do not multiply it.
// Depths beyond depth_limit (a bad cover) are clamped with a warning, and the
// peak is estimated up front and refused beyond memory_limit_gb.
#include "cover/cover_mesh.h"
#include "core/mesh.h"
#include "core/noise.h"
#include "core/ray_scene.h"
#include "core/rng.h"
#include "mold/vdb_grid.h"

#include <openvdb/tools/Composite.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <openvdb/util/NullInterrupter.h>

#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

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

template <class V>
void release(V& v) {
    V().swap(v);
}

double triangle_area(const std::vector<glm::vec3>& p, const uint32_t* t) {
    return 0.5 * glm::length(glm::cross(glm::dvec3(p[t[1]]) - glm::dvec3(p[t[0]]), glm::dvec3(p[t[2]]) - glm::dvec3(p[t[0]])));
}

double mesh_area(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& idx) {
    double a = 0;
    for (size_t f = 0; f + 2 < idx.size(); f += 3) a += triangle_area(p, &idx[f]);
    return a;
}

// Per band voxel: x = distance to the nearest prism, y = that prism's depth.
using DepthGrid = openvdb::Grid<openvdb::Vec2STree>;
const openvdb::Vec2s kNoPrism(std::numeric_limits<float>::max(), 0.0f);

DepthGrid::Ptr prism_depth(const openvdb::FloatGrid& prism, const openvdb::Int32Grid& closest, const OutMesh& mesh) {
    auto out = DepthGrid::create(kNoPrism);
    out->setTransform(prism.transform().copy());
    out->tree().topologyUnion(prism.tree());
    std::vector<openvdb::Vec2STree::LeafNodeType*> leaves;
    out->tree().getNodes(leaves);
    const auto& depth = mesh.attributes.at(0).data;  // snow_depth
    tbb::parallel_for(size_t(0), leaves.size(), [&](size_t i) {
        auto da = prism.getConstAccessor();
        auto ca = closest.getConstAccessor();
        for (auto it = leaves[i]->beginValueOn(); it; ++it) {
            const int32_t t = ca.getValue(it.getCoord());
            if (t < 0 || size_t(t) * 3 + 2 >= mesh.indices.size()) {
                it.setValue(kNoPrism);
                continue;
            }
            const uint32_t* tri = &mesh.indices[size_t(t) * 3];
            it.setValue(openvdb::Vec2s(std::abs(da.getValue(it.getCoord())),
                                       (depth[tri[0]] + depth[tri[1]] + depth[tri[2]]) / 3.0f));
        }
    });
    return out;
}

struct KeepNearer {
    void operator()(openvdb::CombineArgs<openvdb::Vec2s>& a) const {
        a.setResult(a.b()[0] < a.a()[0] ? a.b() : a.a());
        a.setResultIsActive(a.aIsActive() || a.bIsActive());
    }
};

// Area-weighted mean depth over the covered vertices (clamped at `limit`).
double mean_depth(const cover::Coverage& cov, double min_thickness, double limit) {
    double vol = 0, area = 0;
    for (const auto& c : cov.surfaces)
        for (size_t v = 0; v < c.thickness.size(); ++v)
            if (c.thickness[v] > min_thickness) {
                vol += c.area[v] * std::min(c.thickness[v], limit);
                area += c.area[v];
            }
    return area > 0 ? vol / area : 0.0;
}

// Appends the wall time since the last call to result.stage_seconds.
struct StageClock {
    std::vector<std::pair<std::string, double>>& out;
    std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
    void operator()(const char* stage) {
        const auto now = std::chrono::steady_clock::now();
        out.emplace_back(stage, std::chrono::duration<double>(now - last).count());
        last = now;
    }
};

std::string gb(double bytes) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f GB", bytes / 1e9);
    return b;
}

}  // namespace

void check_voxel_size(double v) {
    if (!(v >= kMinVoxel))
        throw InvalidArgument("voxel_size: expected a voxel of at least " + std::to_string(kMinVoxel) +
                              " m (OpenVDB's smallest transform), got " + std::to_string(v));
}

MoldResult build_mold(const cover::Coverage& cov, const std::vector<InputMesh>& meshes, const MoldSettings& s,
                      double cover_depth, const Context* ctx) {
    check_voxel_size(s.voxel_size);
    if (!(s.depth_limit >= 0)) throw InvalidArgument("depth_limit: expected >= 0, got " + std::to_string(s.depth_limit));
    ensure_openvdb();
    MoldResult result;
    StageClock stage{result.stage_seconds};
    const double voxel = s.voxel_size;
    const double smoothing = s.smoothing > 0 ? s.smoothing : 0.25 * cover_depth;
    const int smooth_width = std::clamp(int(std::lround(smoothing / voxel)), 0, 8);
    // Narrow band: room for the box filters and the noise displacement.
    const int band = 3 + smooth_width + int(std::ceil((s.noise_amplitude + s.clump_amplitude) / voxel));
    result.band_voxels = band;
    const float background = float(band * voxel);
    auto xform = voxel_transform(voxel);
    const double min_thickness = 0.05 * voxel;
    const double depth_limit = s.depth_limit > 0 ? s.depth_limit : 10.0 * std::max(cover_depth, voxel);
    // The prisms reach this far into the host (cut away again in step 3): the
    // smoothing, done before the cut, then sees a slab t + sink thick instead
    // of a layer t thin, and leaves its top (a plane) where it is. The sink
    // stays a voxel inside the band, so the host's level set still cuts the
    // prism's bottom away (an open host's band ends there).
    const double sink = (smooth_width + 2) * voxel;

    // How far each covered vertex's prism may sink: `sink`, but at most half
    // the host's thickness below it (a ray cast inward), so a thin plate's
    // prism never pokes out beneath it.
    core::RayScene host_rays;
    for (const auto& m : meshes)
        if ((m.flags & (SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER)) && !m.indices.empty())
            host_rays.add_mesh(m.positions, m.indices);
    host_rays.commit();
    auto sink_of = [&](const cover::CoveredSurface& c) {
        std::vector<float> out(c.positions.size(), 0.0f);
        const float lift = float(1e-4 * voxel);
        tbb::parallel_for(size_t(0), c.positions.size(), [&](size_t v) {
            if (!(c.thickness[v] > min_thickness)) return;
            const glm::vec3 n = c.normals[v];
            core::RayHit h = host_rays.intersect(c.positions[v] - n * lift, -n, 0.0f, float(2 * sink));
            out[v] = float(h.hit ? std::min(sink, 0.5 * (h.t + lift)) : sink);
        });
        return out;
    };

    // The prisms' meshes, with depths clamped at depth_limit.
    std::vector<OutMesh> prisms;
    double max_seen = 0, prism_area = 0, covered_area = 0;
    for (const auto& c : cov.surfaces) {
        size_t clamped = 0;
        for (double t : c.thickness) clamped += t > depth_limit, max_seen = std::max(max_seen, t);
        OutMesh m;
        if (clamped == 0) {
            m = cover::closed_cover_mesh(c, min_thickness, sink_of(c));
        } else {
            cover::CoveredSurface cc = c;
            for (double& t : cc.thickness) t = std::min(t, depth_limit);
            m = cover::closed_cover_mesh(cc, min_thickness, sink_of(cc));
        }
        result.clamped_vertices += clamped;
        for (size_t f = 0; f + 2 < c.indices.size(); f += 3) {
            const uint32_t* t = &c.indices[f];
            if (c.thickness[t[0]] > min_thickness || c.thickness[t[1]] > min_thickness || c.thickness[t[2]] > min_thickness)
                covered_area += triangle_area(c.positions, t);
        }
        if (m.indices.empty()) continue;
        prism_area += mesh_area(m.positions, m.indices);
        prisms.push_back(std::move(m));
    }
    if (result.clamped_vertices > 0 && ctx) {
        ctx->log(SNOWFX_LOG_WARNING, "mold: " + std::to_string(result.clamped_vertices) +
                                         " covered vertices deeper than depth_limit " + std::to_string(depth_limit) +
                                         " m (deepest " + std::to_string(max_seen) + " m) were clamped");
    }

    // The spheres: by default about four per sphere footprint (pi r^2 at the mean depth).
    const double mean = mean_depth(cov, min_thickness, depth_limit);
    const double r_mean = s.point_radius * mean;
    const double density = s.point_density > 0 ? s.point_density : (r_mean > 0 ? 4.0 / (M_PI * r_mean * r_mean) : 0.0);
    const size_t count = s.points > 0 ? size_t(s.points) : size_t(std::llround(density * covered_area));
    Spheres sph;
    double sphere_area = 0;
    if (count > 0 && s.point_radius > 0) {
        // The scatter's points and their spheres (SnowPoint 28 B, centre and radius 32 B), before they exist.
        require_memory(ctx, s.points > 0 ? "points" : "point_density", double(count) * 64,
                       std::to_string(count) + " scattered points");
        auto pts = scatter_points(cov, count, s.seed, min_thickness);
        for (size_t i = 0; i < pts.size(); ++i) {
            const SnowPoint& p = pts[i];
            core::Rng rng(s.seed, core::kStreamNoise, i);
            const double t = std::min(double(p.thickness), depth_limit);
            const double r = s.point_radius * t;
            const double top = t * (1.0 + s.point_jitter * rng.uniform_double());
            if (r < 1.5 * voxel) continue;  // below what the grid resolves
            glm::dvec3 c = glm::dvec3(p.position) + glm::dvec3(p.normal) * (top - r);
            sph.centre.emplace_back(c.x, c.y, c.z);
            sph.radius.push_back(r);
            sphere_area += 4 * M_PI * r * r;
        }
    }
    result.point_count = sph.size();

    // Memory estimate: band voxels of the prisms, the spheres' envelope (their
    // union lies along the prisms' top: at most twice the prism area) and the
    // host near the snow (host_sdf_near: at most twice the prism area), about
    // 12 bytes each at the peak (level set, closest-triangle index, scratch).
    // Measured: the x10 dragon at 2.5 mm peaks at 1.4 GB (cover included) for
    // an estimate of about 2.4 GB.
    double host_area = 0;
    for (const auto& m : meshes)
        if ((m.flags & (SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER)) && !m.indices.empty())
            host_area += mesh_area(m.positions, m.indices);
    const double band_voxels_per_m2 = (2.0 * band + 1) / (voxel * voxel);
    result.estimated_bytes =
        12.0 * band_voxels_per_m2 *
        (prism_area + std::min(sphere_area, 2 * prism_area) + std::min(host_area, 2 * prism_area));
    require_memory(ctx, "voxel_size", result.estimated_bytes,
                   "a mold at " + std::to_string(voxel) + " m voxels (" + std::to_string(band) + "-voxel band)");
    if (s.memory_limit_gb > 0 && result.estimated_bytes > s.memory_limit_gb * 1e9)
        throw InvalidArgument("voxel_size: a mold at " + std::to_string(voxel) + " m needs about " +
                              gb(result.estimated_bytes) + " (snow " + std::to_string(prism_area) + " m^2, host " +
                              std::to_string(host_area) + " m^2, band " + std::to_string(band) +
                              " voxels), over memory_limit_gb " + std::to_string(s.memory_limit_gb) +
                              ": use a larger voxel_size or raise memory_limit_gb");

    stage("prepare");

    // 1. Snow prisms, fused as they are made (the union consumes each grid).
    check(ctx, "mold: level set", 0.0);
    openvdb::FloatGrid::Ptr snow = openvdb::FloatGrid::create(background);
    snow->setTransform(xform);
    snow->setGridClass(openvdb::GRID_LEVEL_SET);
    DepthGrid::Ptr nearest;
    for (size_t i = 0; i < prisms.size(); ++i) {
        openvdb::Int32Grid::Ptr closest = openvdb::Int32Grid::create(-1);
        openvdb::FloatGrid::Ptr g =
            mesh_level_set(prisms[i].positions, prisms[i].indices, voxel, float(band), true, closest.get());
        DepthGrid::Ptr d = prism_depth(*g, *closest, prisms[i]);
        closest.reset();
        if (!nearest) nearest = d;
        else nearest->tree().combineExtended(d->tree(), KeepNearer());
        openvdb::tools::csgUnion(*snow, *g);
        prisms[i] = OutMesh();  // free the mesh now
        check(ctx, "mold: level set", 0.3 * double(i + 1) / double(prisms.size()));
    }
    prisms.clear();
    stage("prisms");

    // 2. Spheres on the scattered points.
    if (sph.size() > 0) {
        openvdb::FloatGrid::Ptr balls = openvdb::FloatGrid::create(background);
        balls->setTransform(xform);
        balls->setGridClass(openvdb::GRID_LEVEL_SET);
        CancelInterrupter irq;
        irq.ctx = ctx;
        openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid, void, CancelInterrupter> raster(*balls, &irq);
        raster.setRmin(1.5);
        raster.rasterizeSpheres(sph);
        raster.finalize(true);
        if (irq.cancelled) throw Cancelled();
        openvdb::tools::csgUnion(*snow, *balls);
    }
    sph = Spheres();
    stage("spheres");
    check(ctx, "mold: host", 0.45);

    // 3. Smoothing, while the prisms still reach into the host (see `sink`):
    // rounded rims and a smooth top, without eroding a thin layer away.
    if (smooth_width > 0) {
        CancelInterrupter irq;
        irq.ctx = ctx;
        openvdb::tools::LevelSetFilter<openvdb::FloatGrid, openvdb::FloatGrid, CancelInterrupter> filter(*snow, &irq);
        filter.gaussian(smooth_width);
        if (irq.cancelled) throw Cancelled();
    }
    stage("smooth");

    // Minus the host, built only near the snow (copying the difference keeps the host grid intact for the second cut and the caller).
    result.host = host_sdf_near(meshes, SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER, voxel, background, *snow);
    const openvdb::FloatGrid& host = *result.host->impl().grid;
    stage("host");
    snow = openvdb::tools::csgDifferenceCopy(*snow, host);
    check(ctx, "mold: smoothing", 0.6);

    // 4. Artist noise.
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
    snow = openvdb::tools::csgDifferenceCopy(*snow, host);
    snow->setName("snow");
    stage("noise");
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
    release(points);
    out.indices.reserve(3 * tris.size() + 6 * quads.size());
    for (const auto& t : tris) out.indices.insert(out.indices.end(), {t[0], t[1], t[2]});
    for (const auto& q : quads) {
        const float d02 = glm::length(out.positions[q[0]] - out.positions[q[2]]);
        const float d13 = glm::length(out.positions[q[1]] - out.positions[q[3]]);
        if (d02 <= d13) out.indices.insert(out.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
        else out.indices.insert(out.indices.end(), {q[0], q[1], q[3], q[1], q[2], q[3]});
    }
    release(tris), release(quads);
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
    stage("mesh");

    // snow_depth: the depth of the prism nearest each vertex; a vertex outside
    // the prisms' band (a sphere's bulge, noise) looks inward along its normal.
    std::vector<float> depth(out.positions.size(), 0.0f);
    if (nearest) {
        tbb::parallel_for(size_t(0), out.positions.size(), [&](size_t v) {
            auto acc = nearest->getConstAccessor();
            for (int step = 0; step <= 4 * band; ++step) {
                const glm::vec3 q = out.positions[v] - out.normals[v] * float(step * voxel);
                const openvdb::Coord ijk = openvdb::Coord::round(xform->worldToIndex(openvdb::Vec3d(q.x, q.y, q.z)));
                const openvdb::Vec2s n = acc.getValue(ijk);
                if (n[0] < kNoPrism[0]) {
                    depth[v] = n[1];
                    break;
                }
            }
        });
    }
    out.attributes.push_back({"snow_depth", 1, std::move(depth)});
    stage("depth");

    auto impl = std::make_unique<Sdf::Impl>();
    impl->grid = snow;
    impl->band = background;
    result.snow = std::make_shared<Sdf>(std::move(impl));
    if (!s.vdb_path.empty()) {
        check(ctx, "mold: writing the VDB", 0.95);
        write_vdb(*result.snow, s.vdb_path);
    }
    check(ctx, "mold", 1.0);
    return result;
}

}  // namespace snowfx::plugin::mold
