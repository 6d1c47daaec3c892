// Glints: the ice facets of a snow surface, each a tiny mirror, seen as
// discrete sparkles in direct sun (docs/snow-look.md has the model and its
// calibration).
//
// The smooth facet lobe (GGX D) is the mean over many facets. A pixel sees
// a finite number of them: N = (footprint area) / d² facets of width d,
// of which a Poisson number with mean λ = N ∫_bin D cos θm dω has its
// normal in a given bin of half-vector directions. The glinting lobe is
//     D_glint(m) = D(m) · count(bin(m)) / λ(bin),
// so E[D_glint] = D for every m, point by point: the glints move energy
// between directions and footprints, never add or remove it (Jakob et al.
// 2014, "Discrete stochastic microfacet models"; Zirr & Kaplanyan 2016,
// "Real-time rendering of procedural multiscale materials").
//   - Bins tile the half-vector hemisphere in the Lambert equal-area map
//     (area there = solid angle); one bin spans the half-vector cone one
//     facet reflects the sun into: the sun's radius and the facet's
//     diffraction lobe (λ_light / d) added in quadrature.
//   - Footprints: counts sit at the vertices of a 3D lattice whose spacing
//     follows the pixel's ray cone (SurfaceHit::footprint) in powers of two
//     above d, interpolated trilinearly between vertices and linearly
//     between the two nearest levels; counts are hashed from (level,
//     vertex, bin), so the pattern is fixed on the surface, continuous, and
//     the samples of one pixel see nearly one value (it converges fast).
//   - The bin is the one of the half vector towards the sun's centre: over
//     the sun's disc the multiplier is one value.
//   - Only directions inside a sun's disc see the discrete facets: for any
//     wider source the bins it covers are so many that count / λ averages
//     to 1 (what a footprint-and-cone query gives), and a point query there
//     would only add noise. Hits without a tracked footprint (after a rough
//     bounce: a wide ray cone) see the smooth lobe.
#pragma once

#include "render/materials/material.h"
#include "render/materials/microfacet.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::render {

class GlintField {
public:
    // facet_size: facet width d, m (> 0); weight: 0 = the smooth lobe, 1 =
    // fully discrete facets; alpha: the facet lobe's GGX roughness.
    GlintField(float facet_size, float weight, float alpha);

    // Suns the glints reflect (their discs set the bins' size).
    void set_sources(const std::vector<GlintSource>& suns);
    bool active() const { return weight_ > 0 && !suns_.empty(); }

    // Multiplier S of D at the half vector of (wo, wi), local shading frame
    // of hit h (z = h.ns): 1 unless wi lies in a sun's disc and h has a
    // footprint. E[S] = 1.
    float multiplier(const SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi) const;

    // The pieces, exposed for tests.
    struct Bin { int i = 0, j = 0; float lambda_per_facet = 0; };  // λ / N
    Bin bin(const glm::vec3& m, float side) const;  // m: unit half vector, z > 0
    static uint32_t poisson(double lambda, double u);  // inverse CDF (normal tail above 64)
    float bin_side(const GlintSource& sun) const;      // Lambert-map side of one bin
    float facet_size() const { return d_; }

private:
    float level_multiplier(const glm::vec3& p, int level, const Bin& b, uint32_t sun) const;
    float vertex_multiplier(const glm::ivec3& v, int level, double lambda, const Bin& b, uint32_t sun) const;

    float d_, weight_;
    GGX ggx_;
    std::vector<GlintSource> suns_;
    std::vector<float> sides_;  // per sun: bin side
};

}  // namespace snowfx::render
