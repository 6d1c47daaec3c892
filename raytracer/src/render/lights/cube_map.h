// Radiance over the sphere as a cube map, importance sampled by blocks of
// texels: the baked sky (light_sky.cpp). Why a cube: an escaped ray's lookup
// is the major axis, one reciprocal and two multiplies, and a sample is a
// point on a face normalised (one square root): no atan2 per lookup, no
// sincos per sample (a lat-long or equal-area map needs both for φ).
//
// Mapping (Y up). Face f = 2k + s holds the directions whose major axis is k
// (0 = x, 1 = y, 2 = z) with sign (-1)^s. Its face coordinates are
//   a = d[(k+1) % 3] / |d[k]|,   b = d[(k+2) % 3] / |d[k]|,   (a, b) ∈ [-1, 1]²,
// and the direction of (a, b) is normalize(e), e[k] = ±1, e[k+1] = a, e[k+2] = b.
// Texel (i, j) of a face of n×n covers a ∈ [-1 + 2i/n, -1 + 2(i+1)/n] and b
// likewise for j. On unit d, 1 + a² + b² = 1/d[k]², so the solid angle
//   dω = da db / (1 + a² + b²)^{3/2} = |d[k]|³ da db.
// Sampling: the density is piecewise constant in (a, b) over blocks of
// sampling_block² texels (the sky is smooth: the tables stay in cache), each
// block weighted by Σ max component · solid angle of its texels (each
// texel's the largest of its 3×3 in-face neighbourhood: see below); the
// solid-angle density is then p(a, b) · (1 + a² + b²)^{3/2} = p(a, b) / |d[k]|³,
// so sample() and pdf() see the same density exactly. The six faces' blocks are
// stacked as one grid of (n/B) × (6n/B) for a marginal/conditional CDF
// (distribution.h). Radiance is stored as half floats relative to the
// map's maximum (relative error <= 2^-11, and sampling and lookups see the
// same stored values), and each texel carries its block's density in its
// fourth half (the CDF is built from those rounded densities): 8 bytes a
// texel; 6×66×66 texels (with the border below) take 209 KB.
// Radiance between texel centres is bilinear in (a, b) over the four
// nearest texel centres: seen directly, a sky of 1.4° texels looked up
// nearest showed their steps as bands. Each face carries a border ring of
// texels baked at its centres continued past the edge (directions on the
// neighbouring faces), so the interpolation runs up to the edge and the
// two faces meet without a step. Lookups and samples use the same
// interpolation, so light sampling and escaped rays estimate one radiance
// function (the density stays the blocks', and is not 0 where the
// interpolation reaches from a lit texel into a black one).
#pragma once

#include "render/sampling/distribution.h"
#include "render/perf/simd8.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace snowfx::render {

class CubeMap {
public:
    // face_size n and sampling_block B: powers of two, B <= n. `radiance` is
    // evaluated at each texel's centre direction.
    CubeMap(int face_size, int sampling_block, const std::function<glm::vec3(const glm::vec3&)>& radiance);
    glm::vec3 radiance(const glm::vec3& dir) const;
    float pdf(const glm::vec3& dir) const;  // solid angle
    // radiance(dir) and pdf(dir) from one lookup (escaped rays need both).
    glm::vec3 radiance_pdf(const glm::vec3& dir, float* pdf) const;
    // Direction with solid-angle density *pdf, and its radiance.
    glm::vec3 sample(glm::vec2 u, float* pdf, glm::vec3* radiance) const;
    // The same for n directions or samples at once: in chunks of kBatch,
    // every texel's read is started before the first is used (the misses
    // overlap). The results are those of the single calls.
    static constexpr int kBatch = 64;
    void radiance_pdf_many(int n, const glm::vec3* dirs, glm::vec3* radiance, float* pdf) const;
    void sample_many(int n, const glm::vec2* u, glm::vec3* dirs, float* pdf, glm::vec3* radiance) const;
    // Solid-angle mean of the luminance over the sphere.
    float mean_luminance() const { return mean_luminance_; }

    // The texel a direction falls in (face, column i from a, row j from b).
    struct Texel { int face, i, j; };
    Texel texel(const glm::vec3& dir) const;
    int face_size() const { return n_; }
    int sampling_block() const { return 1 << block_shift_; }
    // Unit direction of face coordinates (a, b) on face f.
    static glm::vec3 direction(int face, float a, float b);
    glm::vec3 texel_centre(int face, int i, int j) const;
    // Exact solid angle of texel (i, j) (the same on every face).
    double texel_solid_angle(int i, int j) const;

private:
    // The texels radiance is interpolated from at a point of a face: the
    // lower corner's index (the others are +1, +p_, +p_ + 1) and the
    // weights of the next column and row.
    struct Footprint { int corner; float tx, ty; };
    // The kernels, written once over the float type F (float or simd::f8)
    // and its integer lanes I (int32_t or simd::i8): one lane and eight
    // agree bit for bit by construction (cube_map.cpp).
    // The footprint at X = (a + 1) n/2, Y = (b + 1) n/2 (texel units) on `face`.
    template <class F, class I>
    void corner(I face, F X, F Y, I* corner, F* tx, F* ty) const;
    // A direction's texel index (whose block density is the pdf), 1 / |d[k]|
    // and footprint.
    template <class F, class I>
    void locate_k(F x, F y, F z, I* texel, F* inv_major, I* fp_corner, F* tx, F* ty) const;
    // sample_texel() after its CDF step: the texel index, the Jacobian, the
    // unit direction and the footprint of the grid point (su, v).
    template <class F, class I>
    void sample_k(F su, F v, I* texel, F* jacobian, F* dx, F* dy, F* dz, I* fp_corner, F* tx, F* ty) const;
    struct Ref { int texel; float inv_major; Footprint fp; };
    Ref locate(const glm::vec3& d) const;
    // locate() of n directions (x, y, z apart), n a multiple of 8, in SIMD.
    void locate_lanes(int n, const float* dx, const float* dy, const float* dz, int32_t* texel, float* inv_major,
                      Footprint* fp) const;
    // sample() up to its texel reads: the texel index, the unit direction,
    // the Jacobian |d[k]|^-3 = (1 + a² + b²)^{3/2} and the footprint.
    int sample_texel(glm::vec2 u, glm::vec3* dir, float* jacobian, Footprint* fp) const;
    // sample_texel() after its CDF step for n lanes (a multiple of 8) in SIMD.
    void sample_lanes(int n, const float* su, const float* v, int32_t* texel, float* jacobian, float* dx, float* dy,
                      float* dz, Footprint* fp) const;
    // Bilinear radiance over a footprint's four texels.
    glm::vec3 radiance_at(const Footprint& fp) const;
    void prefetch(const Footprint& fp) const;
    float texel_pdf(uint64_t texel) const;  // its block's density per unit (a, b) area
    // Index of texel (i, j) of `face`, i and j in [-1, n] (the border ring).
    size_t padded(int face, int i, int j) const { return (size_t(face) * p_ + size_t(j + 1)) * p_ + size_t(i + 1); }
    // padded() of int32_t or simd::i8 lanes.
    template <class I>
    I padded_index(I face, I i, I j) const { return (face * p_ + j + 1) * p_ + i + 1; }
    int n_, p_, block_shift_;   // p = n + 2 (a face with its border), B = 2^block_shift_
    // R, G, B halves of L / half_scale_, then the half of the block's density
    // / pdf_scale_ (0 on the border); (face, j + 1, i + 1) row-major, p_ × p_ a face.
    std::vector<uint64_t> texels_;
    float half_scale_ = 1, pdf_scale_ = 1;
    std::unique_ptr<Distribution2D> dist_;
    float mean_luminance_ = 0;
};

}  // namespace snowfx::render
