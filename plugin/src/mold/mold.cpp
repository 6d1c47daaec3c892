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
#include "core/stage_clock.h"
#include "mold/vdb_grid.h"
#include "snowfx/common/constants.h"
#include "snowfx/common/perlin.h"

#include <openvdb/tools/Composite.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <openvdb/util/NullInterrupter.h>

#include <tbb/parallel_for.h>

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


std::string gb(double bytes) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f GB", bytes / 1e9);
    return b;
}

// The grid's scales, from the settings and the cover's depth.
struct MoldPlan {
    double voxel = 0;
    int smooth_width = 0;  // Gaussian filter width in voxels
    int band = 0;          // narrow band half-width in voxels
    float background = 0;  // the band's outside distance
    openvdb::math::Transform::Ptr xform;
    double min_thickness = 0, depth_limit = 0;
    // The prisms reach this far into the host (cut away again in step 3): the
    // smoothing, done before the cut, then sees a slab t + sink thick instead
    // of a layer t thin, and leaves its top (a plane) where it is. The sink
    // stays a voxel inside the band, so the host's level set still cuts the
    // prism's bottom away (an open host's band ends there).
    double sink = 0;
};

MoldPlan plan_mold(const MoldSettings& s, double cover_depth) {
    MoldPlan p;
    p.voxel = s.voxel_size;
    const double smoothing = s.smoothing > 0 ? s.smoothing : 0.25 * cover_depth;
    p.smooth_width = std::clamp(int(std::lround(smoothing / p.voxel)), 0, 8);
    // Narrow band: room for the box filters and the noise displacement.
    p.band = 3 + p.smooth_width + int(std::ceil((s.noise_amplitude + s.clump_amplitude) / p.voxel));
    p.background = float(p.band * p.voxel);
    p.xform = voxel_transform(p.voxel);
    p.min_thickness = 0.05 * p.voxel;
    p.depth_limit = s.depth_limit > 0 ? s.depth_limit : 10.0 * std::max(cover_depth, p.voxel);
    p.sink = (p.smooth_width + 2) * p.voxel;
    return p;
}

bool is_host(const InputMesh& m) {
    return (m.flags & (SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER)) && !m.indices.empty();
}

// Each covered surface's closed prism, depths clamped at depth_limit.
struct Prisms {
    std::vector<OutMesh> meshes;
    double area = 0;          // of the prisms' surfaces
    double covered_area = 0;  // of the host faces with snow
};

Prisms make_prisms(const cover::Coverage& cov, const std::vector<InputMesh>& meshes, const MoldPlan& plan,
                   MoldResult& result, const Context* ctx) {
    // How far each covered vertex's prism may sink: `sink`, but at most half
    // the host's thickness below it (a ray cast inward), so a thin plate's
    // prism never pokes out beneath it.
    core::RayScene host_rays;
    for (const auto& m : meshes)
        if (is_host(m)) host_rays.add_mesh(m.positions, m.indices);
    host_rays.commit();
    auto sink_of = [&](const cover::CoveredSurface& c) {
        std::vector<float> out(c.positions.size(), 0.0f);
        const float lift = float(1e-4 * plan.voxel);
        tbb::parallel_for(size_t(0), c.positions.size(), [&](size_t v) {
            if (!(c.thickness[v] > plan.min_thickness)) return;
            const glm::vec3 n = c.normals[v];
            core::RayHit h = host_rays.intersect(c.positions[v] - n * lift, -n, 0.0f, float(2 * plan.sink));
            out[v] = float(h.hit ? std::min(plan.sink, 0.5 * (h.t + lift)) : plan.sink);
        });
        return out;
    };

    Prisms p;
    double max_seen = 0;
    for (const auto& c : cov.surfaces) {
        size_t clamped = 0;
        for (double t : c.thickness) clamped += t > plan.depth_limit, max_seen = std::max(max_seen, t);
        OutMesh m;
        if (clamped == 0) {
            m = cover::closed_cover_mesh(c, plan.min_thickness, sink_of(c));
        } else {
            cover::CoveredSurface cc = c;
            for (double& t : cc.thickness) t = std::min(t, plan.depth_limit);
            m = cover::closed_cover_mesh(cc, plan.min_thickness, sink_of(cc));
        }
        result.clamped_vertices += clamped;
        for (size_t f = 0; f + 2 < c.indices.size(); f += 3) {
            const uint32_t* t = &c.indices[f];
            if (c.thickness[t[0]] > plan.min_thickness || c.thickness[t[1]] > plan.min_thickness ||
                c.thickness[t[2]] > plan.min_thickness)
                p.covered_area += triangle_area(c.positions, t);
        }
        if (m.indices.empty()) continue;
        p.area += mesh_area(m.positions, m.indices);
        p.meshes.push_back(std::move(m));
    }
    if (result.clamped_vertices > 0 && ctx) {
        ctx->log(SNOWFX_LOG_WARNING, "mold: " + std::to_string(result.clamped_vertices) +
                                         " covered vertices deeper than depth_limit " + std::to_string(plan.depth_limit) +
                                         " m (deepest " + std::to_string(max_seen) + " m) were clamped");
    }
    return p;
}

// The spheres: by default about four per sphere footprint (pi r^2 at the mean
// depth). `sphere_area` gets their total surface.
Spheres scatter_spheres(const cover::Coverage& cov, const MoldSettings& s, const MoldPlan& plan, double covered_area,
                        const Context* ctx, double& sphere_area) {
    const double mean = mean_depth(cov, plan.min_thickness, plan.depth_limit);
    const double r_mean = s.point_radius * mean;
    const double density = s.point_density > 0 ? s.point_density : (r_mean > 0 ? 4.0 / (common::kPi * r_mean * r_mean) : 0.0);
    const size_t count = s.points > 0 ? size_t(s.points) : size_t(std::llround(density * covered_area));
    Spheres sph;
    sphere_area = 0;
    if (count == 0 || !(s.point_radius > 0)) return sph;
    // The scatter's points and their spheres (SnowPoint 28 B, centre and radius 32 B), before they exist.
    require_memory(ctx, s.points > 0 ? "points" : "point_density", double(count) * 64,
                   std::to_string(count) + " scattered points");
    auto pts = scatter_points(cov, count, s.seed, plan.min_thickness);
    for (size_t i = 0; i < pts.size(); ++i) {
        const SnowPoint& p = pts[i];
        core::Rng rng(s.seed, core::kStreamNoise, i);
        const double t = std::min(double(p.thickness), plan.depth_limit);
        const double r = s.point_radius * t;
        const double top = t * (1.0 + s.point_jitter * rng.uniform_double());
        if (r < 1.5 * plan.voxel) continue;  // below what the grid resolves
        glm::dvec3 c = glm::dvec3(p.position) + glm::dvec3(p.normal) * (top - r);
        sph.centre.emplace_back(c.x, c.y, c.z);
        sph.radius.push_back(r);
        sphere_area += 4 * common::kPi * r * r;
    }
    return sph;
}

// Memory estimate: band voxels of the prisms, the spheres' envelope (their
// union lies along the prisms' top: at most twice the prism area) and the
// host near the snow (host_sdf_near: at most twice the prism area), about
// 12 bytes each at the peak (level set, closest-triangle index, scratch).
// Measured: the x10 dragon at 2.5 mm peaks at 1.4 GB (cover included) for
// an estimate of about 2.4 GB. Refuses a mold over the limits.
double estimate_memory(const std::vector<InputMesh>& meshes, const MoldSettings& s, const MoldPlan& plan,
                       double prism_area, double sphere_area, const Context* ctx) {
    double host_area = 0;
    for (const auto& m : meshes)
        if (is_host(m)) host_area += mesh_area(m.positions, m.indices);
    const double band_voxels_per_m2 = (2.0 * plan.band + 1) / (plan.voxel * plan.voxel);
    const double bytes = 12.0 * band_voxels_per_m2 *
                         (prism_area + std::min(sphere_area, 2 * prism_area) + std::min(host_area, 2 * prism_area));
    require_memory(ctx, "voxel_size", bytes,
                   "a mold at " + std::to_string(plan.voxel) + " m voxels (" + std::to_string(plan.band) +
                       "-voxel band)");
    if (s.memory_limit_gb > 0 && bytes > s.memory_limit_gb * 1e9)
        throw InvalidArgument("voxel_size: a mold at " + std::to_string(plan.voxel) + " m needs about " + gb(bytes) +
                              " (snow " + std::to_string(prism_area) + " m^2, host " + std::to_string(host_area) +
                              " m^2, band " + std::to_string(plan.band) + " voxels), over memory_limit_gb " +
                              std::to_string(s.memory_limit_gb) + ": use a larger voxel_size or raise memory_limit_gb");
    return bytes;
}

openvdb::FloatGrid::Ptr empty_level_set(const MoldPlan& plan) {
    openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(plan.background);
    g->setTransform(plan.xform);
    g->setGridClass(openvdb::GRID_LEVEL_SET);
    return g;
}

// Step 1: the prisms fused as they are made (the union consumes each grid);
// `nearest` gets each band voxel's nearest prism distance and depth.
openvdb::FloatGrid::Ptr fuse_prisms(std::vector<OutMesh>& prisms, const MoldPlan& plan, DepthGrid::Ptr& nearest,
                                    const Context* ctx) {
    openvdb::FloatGrid::Ptr snow = empty_level_set(plan);
    for (size_t i = 0; i < prisms.size(); ++i) {
        openvdb::Int32Grid::Ptr closest = openvdb::Int32Grid::create(-1);
        openvdb::FloatGrid::Ptr g =
            mesh_level_set(prisms[i].positions, prisms[i].indices, plan.voxel, float(plan.band), true, closest.get());
        DepthGrid::Ptr d = prism_depth(*g, *closest, prisms[i]);
        closest.reset();
        if (!nearest) nearest = d;
        else nearest->tree().combineExtended(d->tree(), KeepNearer());
        openvdb::tools::csgUnion(*snow, *g);
        prisms[i] = OutMesh();  // free the mesh now
        check(ctx, "mold: level set", 0.3 * double(i + 1) / double(prisms.size()));
    }
    prisms.clear();
    return snow;
}

// Step 2: spheres on the scattered points.
void fuse_spheres(openvdb::FloatGrid& snow, const Spheres& sph, const MoldPlan& plan, const Context* ctx) {
    if (sph.size() == 0) return;
    openvdb::FloatGrid::Ptr balls = empty_level_set(plan);
    CancelInterrupter irq;
    irq.ctx = ctx;
    openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid, void, CancelInterrupter> raster(*balls, &irq);
    raster.setRmin(1.5);
    raster.rasterizeSpheres(sph);
    raster.finalize(true);
    if (irq.cancelled) throw Cancelled();
    openvdb::tools::csgUnion(snow, *balls);
}

// Step 3's smoothing (before the host is cut away, see MoldPlan::sink):
// rounded rims and a smooth top, without eroding a thin layer away.
void smooth(openvdb::FloatGrid& snow, int width, const Context* ctx) {
    if (width <= 0) return;
    CancelInterrupter irq;
    irq.ctx = ctx;
    openvdb::tools::LevelSetFilter<openvdb::FloatGrid, openvdb::FloatGrid, CancelInterrupter> filter(snow, &irq);
    filter.gaussian(width);
    if (irq.cancelled) throw Cancelled();
}

// Step 4: artist noise (fBm and Worley clumps) displacing the level set.
void add_noise(openvdb::FloatGrid& snow, const MoldSettings& s, const openvdb::math::Transform& xform) {
    if (!(s.noise_amplitude > 0 || s.clump_amplitude > 0)) return;
    std::vector<openvdb::FloatTree::LeafNodeType*> leaves;
    snow.tree().getNodes(leaves);
    const uint64_t nseed = common::mix64(s.seed ^ 0x6e6f697365ull);
    const common::Perlin<float> noise(nseed);
    tbb::parallel_for(size_t(0), leaves.size(), [&](size_t i) {
        for (auto it = leaves[i]->beginValueOn(); it; ++it) {
            openvdb::Vec3d w = xform.indexToWorld(it.getCoord());
            glm::vec3 p(float(w.x()), float(w.y()), float(w.z()));
            double d = 0;
            if (s.noise_amplitude > 0) {
                const glm::vec3 q = p * float(s.noise_frequency);
                d += s.noise_amplitude * noise.fbm(q.x, q.y, q.z, 4);
            }
            if (s.clump_amplitude > 0)
                d += s.clump_amplitude * 2.0 * (0.5 - core::worley(p * float(s.clump_frequency), nseed + 1));
            it.setValue(float(it.getValue() - d));
        }
    });
}

// Step 5: the surface as triangles (quads split along their shorter
// diagonal), oriented outward; returns the enclosed volume.
double surface_mesh(const openvdb::FloatGrid& snow, double adaptivity, OutMesh& out) {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> tris;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(snow, points, tris, quads, 0.0, adaptivity);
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
    out.normals = core::vertex_normals(out.positions, out.indices);
    return vol;
}

// snow_depth: the depth of the prism nearest each vertex; a vertex outside
// the prisms' band (a sphere's bulge, noise) looks inward along its normal.
std::vector<float> vertex_depths(const OutMesh& out, const DepthGrid* nearest, const MoldPlan& plan) {
    std::vector<float> depth(out.positions.size(), 0.0f);
    if (!nearest) return depth;
    tbb::parallel_for(size_t(0), out.positions.size(), [&](size_t v) {
        auto acc = nearest->getConstAccessor();
        for (int step = 0; step <= 4 * plan.band; ++step) {
            const glm::vec3 q = out.positions[v] - out.normals[v] * float(step * plan.voxel);
            const openvdb::Coord ijk = openvdb::Coord::round(plan.xform->worldToIndex(openvdb::Vec3d(q.x, q.y, q.z)));
            const openvdb::Vec2s n = acc.getValue(ijk);
            if (n[0] < kNoPrism[0]) {
                depth[v] = n[1];
                break;
            }
        }
    });
    return depth;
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
    core::StageClock stage{result.stage_seconds};
    const MoldPlan plan = plan_mold(s, cover_depth);
    result.band_voxels = plan.band;

    Prisms prisms = make_prisms(cov, meshes, plan, result, ctx);
    double sphere_area = 0;
    Spheres sph = scatter_spheres(cov, s, plan, prisms.covered_area, ctx, sphere_area);
    result.point_count = sph.size();
    result.estimated_bytes = estimate_memory(meshes, s, plan, prisms.area, sphere_area, ctx);
    stage("prepare");

    // 1. Snow prisms.
    check(ctx, "mold: level set", 0.0);
    DepthGrid::Ptr nearest;
    openvdb::FloatGrid::Ptr snow = fuse_prisms(prisms.meshes, plan, nearest, ctx);
    stage("prisms");

    // 2. Spheres on the scattered points.
    fuse_spheres(*snow, sph, plan, ctx);
    sph = Spheres();
    stage("spheres");
    check(ctx, "mold: host", 0.45);

    // 3. Smoothing, then minus the host, built only near the snow (copying the
    // difference keeps the host grid intact for the second cut and the caller).
    smooth(*snow, plan.smooth_width, ctx);
    stage("smooth");
    result.host = host_sdf_near(meshes, SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER, plan.voxel, plan.background, *snow);
    const openvdb::FloatGrid& host = *result.host->impl().grid;
    stage("host");
    snow = openvdb::tools::csgDifferenceCopy(*snow, host);
    check(ctx, "mold: smoothing", 0.6);

    // 4. Artist noise, the host subtracted again.
    add_noise(*snow, s, *plan.xform);
    snow = openvdb::tools::csgDifferenceCopy(*snow, host);
    snow->setName("snow");
    stage("noise");
    check(ctx, "mold: meshing", 0.8);

    // 5. Mesh.
    OutMesh& out = result.mesh;
    out.name = "mold:snow";
    out.material = "snow";
    out.source_object = cov.surfaces.size() == 1 ? int32_t(cov.surfaces[0].object_id) : -1;
    result.volume_m3 = surface_mesh(*snow, s.adaptivity, out);
    stage("mesh");
    out.attributes.push_back({"snow_depth", 1, vertex_depths(out, nearest.get(), plan)});
    stage("depth");

    auto impl = std::make_unique<Sdf::Impl>();
    impl->grid = snow;
    impl->band = plan.background;
    result.snow = std::make_shared<Sdf>(std::move(impl));
    if (!s.vdb_path.empty()) {
        check(ctx, "mold: writing the VDB", 0.95);
        write_vdb(*result.snow, s.vdb_path);
    }
    check(ctx, "mold", 1.0);
    return result;
}

}  // namespace snowfx::plugin::mold
