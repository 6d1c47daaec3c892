// The snow volume mold: the coverage (cover/coverage.h) turned into a
// watertight, 2-manifold, outward-oriented snow mesh through OpenVDB level
// sets: the coverage's snow prisms (offset-surface union) fused with spheres
// on points scattered over the covered surface (radius from the local depth),
// smoothed while the prisms still reach into the host (so thin layers
// survive), minus the host, with artist noise (fBm and Worley clumps), meshed.
//
// A stable C++ API for the other plugin areas (grains uses Sdf). No OpenVDB
// type appears here: OpenVDB stays inside mold/*.cpp.
#pragma once

#include "abi/generator.h"
#include "cover/coverage.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace snowfx::plugin::mold {

// A narrow-band signed distance field (metres; negative inside), sampled
// trilinearly. Thread-safe reads.
class Sdf {
public:
    struct Impl;
    explicit Sdf(std::unique_ptr<Impl> impl);
    ~Sdf();
    double voxel_size() const;
    double band() const;  // half-width (m): |distance| saturates at this value away from the surface
    float distance(const glm::vec3& world) const;
    glm::vec3 gradient(const glm::vec3& world) const;  // unnormalised
    // Bounding box of the active (narrow band) voxels, world space.
    void bounds(glm::vec3& lo, glm::vec3& hi) const;
    const Impl& impl() const { return *impl_; }
private:
    std::unique_ptr<Impl> impl_;
};

// Signed distance to the union of the meshes whose flags match `flag_mask`
// (e.g. SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER): negative inside closed
// meshes and behind open ones (a ground plane's underside), within band_m.
std::shared_ptr<const Sdf> host_sdf(const std::vector<InputMesh>& meshes, uint32_t flag_mask, double voxel_size,
                                    double band_m);

struct MoldSettings {
    double voxel_size = 0.01;     // m
    double adaptivity = 0.0;      // 0..1, volumeToMesh adaptivity
    int64_t points = 0;           // scattered points; 0 = from point_density
    double point_density = 0;     // points per m^2 of covered surface; 0 = 4 / (pi r^2), r = point_radius * mean depth
    double point_radius = 0.5;    // sphere radius as a fraction of the local depth
    double point_jitter = 0.1;    // each sphere's top rises by U[0, jitter] * local depth
    double smoothing = 0;         // m; 0 = a quarter of the cover depth
    double noise_amplitude = 0;   // m, fBm displacement
    double noise_frequency = 10;  // 1/m
    double clump_amplitude = 0;   // m, Worley clumps
    double clump_frequency = 5;   // 1/m
    uint64_t seed = 0;
    // Appended (keep the order above for source compatibility).
    double depth_limit = 0;         // m, cap on the depth the mold builds (bad cover input); 0 = 10 * cover depth
    double memory_limit_gb = 16;    // refuse (InvalidArgument) when the estimated peak exceeds this; 0 = no limit
    std::string vdb_path;           // if not empty: the final snow level set is written there (.vdb)
};

struct MoldResult {
    OutMesh mesh;                      // "mold:snow", per-vertex snow_depth
    std::shared_ptr<const Sdf> snow;   // the final snow level set
    std::shared_ptr<const Sdf> host;   // the host level set it was cut by
    size_t point_count = 0;
    double volume_m3 = 0;              // of the mesh
    // Appended.
    size_t clamped_vertices = 0;       // covered-surface vertices deeper than depth_limit (clamped)
    double estimated_bytes = 0;        // the memory estimate checked against memory_limit_gb
    int band_voxels = 0;               // narrow-band half-width used
    std::vector<std::pair<std::string, double>> stage_seconds;  // wall time per stage (for bench/)
};

// OpenVDB refuses a transform whose voxel volume is below ~1.5e-15 m^3
// ("Non-zero scale values required" at 1.1e-5 m): the smallest voxel_size.
constexpr double kMinVoxel = 2e-5;
// Throws InvalidArgument "voxel_size: expected >= 2e-05 m ..., got X".
void check_voxel_size(double voxel_size);

// `cover_depth` is the cover's h0 (used for the automatic smoothing radius).
MoldResult build_mold(const cover::Coverage& coverage, const std::vector<InputMesh>& meshes, const MoldSettings& s,
                      double cover_depth, const Context* ctx);

// Points scattered over the covered surfaces (area-weighted, deterministic
// per point index), only where the snow is thicker than min_thickness.
struct SnowPoint { glm::vec3 position, normal; float thickness; };
std::vector<SnowPoint> scatter_points(const cover::Coverage& coverage, size_t count, uint64_t seed,
                                      double min_thickness);

// Writes a level set (e.g. MoldResult::snow) as one FloatGrid named `grid_name`
// (class level set) to an OpenVDB file: a temporary file beside it, then
// renamed. Throws InvalidArgument naming `param` when it cannot be written.
void write_vdb(const Sdf& sdf, const std::string& path, const std::string& grid_name = "snow",
               const std::string& param = "vdb_path");

// The mold's parameter table (appended to cover::cover_params() by the "mold" generator).
std::vector<ParamDef> mold_params();
MoldSettings mold_settings(const Params& p, uint64_t seed);

}  // namespace snowfx::plugin::mold
