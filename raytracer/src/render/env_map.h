// Latitude-longitude radiance map over the sphere with importance sampling
// by a marginal/conditional CDF of max-component·sin θ. Texels are piecewise
// constant, so lookup and pdf are exactly consistent. Each texel keeps its
// radiance and its sampling density side by side: an escaped ray reads one
// cache line for both.
// Smooth maps sampled by blocks (the sky) can instead keep their radiance
// as half floats relative to the map's maximum (8 bytes a texel, relative
// error <= 2^-11, far below any Monte Carlo noise; sampling and lookups see
// the same stored values, so the estimator stays unbiased for that map) and
// the densities in the small per-block table: the 256×128 sky then takes
// 256 KB instead of 512 KB (every escaped ray and every sky sample reads it
// at random, competing with the traversal for the caches).
// Mapping (Y up): φ = atan2(x, z) ∈ [0, 2π) is the column (u = φ/2π);
// `rotation` turns the map about +Y. The row is, for
//   LatLong:   θ = acos(y) ∈ [0, π] (v = θ/π, row 0 = zenith): image files;
//   EqualArea: y itself (v = (1 - y)/2, row 0 = zenith): every texel spans the
//              same solid angle 4π/(w h), so the density has no sin θ term, a
//              lookup needs no atan2 for θ and a sample no sincos for it. The
//              baked sky uses it (smooth at the zenith, where rows are coarse).
#pragma once

#include "render/distribution.h"
#include "render/texture.h"

#include <memory>
#include <vector>

namespace snowfx::render {

class EnvironmentMap {
public:
    // sampling_block > 1: the sampling density is piecewise constant over
    // blocks of sampling_block² texels (their mean), for smooth maps (the sky):
    // its tables then stay in cache. It must divide the width and height.
    enum class Storage { Float, Half };
    enum class Mapping { LatLong, EqualArea };
    EnvironmentMap(Image img, float rotation, bool importance_sampling, int sampling_block = 1,
                   Storage storage = Storage::Float, Mapping mapping = Mapping::LatLong);
    glm::vec3 radiance(const glm::vec3& dir) const;
    // Direction with density *pdf (solid angle).
    glm::vec3 sample(glm::vec2 u, float* pdf, glm::vec3* radiance) const;
    float pdf(const glm::vec3& dir) const;
    // radiance(dir) and pdf(dir) from one lookup (escaped rays need both).
    glm::vec3 radiance_pdf(const glm::vec3& dir, float* pdf) const;
    // Solid-angle mean of the luminance over the sphere.
    float mean_luminance() const { return mean_luminance_; }

private:
    struct Texel { glm::vec3 L; float pdf; };  // pdf: per unit (u, v) area
    // A texel: its index and its sampling block's index.
    struct TexelRef { int index, block; };
    glm::vec2 to_uv(const glm::vec3& d) const;
    TexelRef texel_at(glm::vec2 uv) const;
    // Radiance and (u, v) density of a texel, from whichever storage is used.
    glm::vec3 texel_radiance(TexelRef t) const;
    float texel_pdf(TexelRef t) const;
    // Solid-angle density of direction d from its texel's (u, v) density.
    float pdf_uv(float bin_pdf, const glm::vec3& d) const;
    int width_, height_;
    std::vector<Texel> texels_;            // Storage::Float
    std::vector<uint64_t> half_texels_;    // Storage::Half: R, G, B halves of L / half_scale_
    std::vector<float> block_pdf_;         // Storage::Half: per sampling block
    float half_scale_ = 1;
    int block_ = 1;
    // Sampling block of a column / first block of a row (no divisions per lookup).
    std::vector<int> column_block_, row_block_;
    Mapping mapping_;
    float rotation_;
    float mean_luminance_ = 0;
    bool importance_;
    std::unique_ptr<Distribution2D> dist_;
};

}  // namespace snowfx::render
