// Grains to a surface mesh through an OpenVDB level set (see grain_fusion.h).
#include "grains/grain_fusion.h"

#include "abi/generator.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::grains {
namespace {

// The particle-list concept ParticlesToLevelSet reads.
struct GrainList {
    using PosType = openvdb::Vec3R;
    const std::vector<glm::vec4>& g;
    size_t size() const { return g.size(); }
    void getPos(size_t n, openvdb::Vec3R& p) const { p = openvdb::Vec3R(g[n].x, g[n].y, g[n].z); }
    void getPosRad(size_t n, openvdb::Vec3R& p, openvdb::Real& r) const {
        getPos(n, p);
        r = g[n].w;
    }
};

}  // namespace

FusedMesh fuse_grains(const std::vector<glm::vec4>& grains, float voxel_size, float closing, const HostSdf* host) {
    if (!(voxel_size > 0) || !std::isfinite(voxel_size))
        throw plugin::InvalidArgument("fuse_voxel_size: expected a finite number > 0 (m)");
    FusedMesh out;
    if (grains.empty()) return out;
    openvdb::initialize();
    const float half_width = 3.0f + std::ceil(std::max(0.0f, closing) / voxel_size);
    auto grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel_size, half_width);
    {
        openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid);
        raster.setRmin(1.5);
        GrainList list{grains};
        raster.rasterizeSpheres(list);
        raster.finalize(true);
    }
    if (closing > 0) {
        openvdb::tools::LevelSetFilter<openvdb::FloatGrid> filter(*grid);
        filter.offset(-closing);  // dilate
        filter.offset(closing);   // erode back
    }
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> tris;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(*grid, points, tris, quads, 0.0, 0.0);
    out.positions.reserve(points.size());
    for (auto& p : points) out.positions.emplace_back(p.x(), p.y(), p.z());
    // OpenVDB winds its polygons clockwise seen from outside: reverse them.
    out.indices.reserve(3 * tris.size() + 6 * quads.size());
    for (auto& t : tris) out.indices.insert(out.indices.end(), {t[2], t[1], t[0]});
    for (auto& q : quads) out.indices.insert(out.indices.end(), {q[2], q[1], q[0], q[3], q[2], q[0]});
    out.normals.assign(out.positions.size(), glm::vec3(0.0f));
    for (size_t i = 0; i < out.indices.size(); i += 3) {  // sequential: a fixed summation order
        uint32_t a = out.indices[i], b = out.indices[i + 1], c = out.indices[i + 2];
        glm::vec3 n = glm::cross(out.positions[b] - out.positions[a], out.positions[c] - out.positions[a]);
        out.normals[a] += n, out.normals[b] += n, out.normals[c] += n;
    }
    for (auto& n : out.normals) {
        float l = glm::length(n);
        n = l > 0 ? n / l : glm::vec3(0, 1, 0);
    }
    out.snow_depth.assign(out.positions.size(), 0.0f);
    if (host)
        tbb::parallel_for(size_t(0), out.positions.size(),
                          [&](size_t i) { out.snow_depth[i] = std::max(0.0f, host->distance(out.positions[i])); });
    return out;
}

}  // namespace snowfx::plugin::grains
