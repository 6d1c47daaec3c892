// Glints of the snow material (render/materials/glints.h): the discrete
// facet lobe is the smooth lobe on average — point by point in direction,
// and in the lobe's albedo — its counts are Poisson with the mean the facet
// density gives, and the pattern is a fixed property of the surface.
#include "media/rng.h"
#include "render/materials/glints.h"
#include "render/materials/material_registry.h"
#include "render/sampling/sampling.h"
#include "scene/param_reader.h"

#include <gtest/gtest.h>
#include <cmath>

using namespace snowfx;
using namespace snowfx::render;

namespace {

constexpr float kSunRadius = 0.53f * kPi / 360;  // the real sun's angular radius, rad

// Every axis-aligned shading normal and one oblique: the field must not
// depend on the orientation of the surface.
const glm::vec3 kNormals[] = {{0, 1, 0}, {0, -1, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 0, -1},
                              glm::normalize(glm::vec3(0.3f, 0.8f, -0.5f))};

// A sun whose direction makes the half vector of (wo, sun) lie `tilt` rad
// from the normal (local frame of n): wo and the sun mirror each other
// about a half vector tilted by `tilt` about the local y axis.
struct GlintCase {
    SurfaceHit hit;
    glm::vec3 wo_local, sun_local;
    GlintSource sun;
};
GlintCase setup(const glm::vec3& n, float tilt, float view_angle, float footprint) {
    GlintCase s;
    s.hit.ns = s.hit.ng = n;
    s.hit.footprint = footprint;
    const glm::vec3 m(std::sin(tilt), 0, std::cos(tilt));
    // wo at view_angle from m in the x-z plane; the sun its mirror image about m.
    const glm::vec3 t(std::cos(tilt), 0, -std::sin(tilt));
    s.wo_local = std::cos(view_angle) * m + std::sin(view_angle) * t;
    s.sun_local = 2 * glm::dot(s.wo_local, m) * m - s.wo_local;
    const Frame f(n);
    s.sun.dir = glm::normalize(f.to_world(s.sun_local));
    s.sun.half_angle = kSunRadius;
    return s;
}

// A point on the plane through `origin` perpendicular to n.
glm::vec3 point_on_plane(const glm::vec3& origin, const glm::vec3& n, media::Rng& rng, float extent) {
    const Frame f(n);
    return origin + f.to_world(glm::vec3(float((rng.uniform() - 0.5) * extent), float((rng.uniform() - 0.5) * extent), 0));
}

}  // namespace

TEST(GlintCounts, PoissonInverseCdfHasMeanAndVarianceLambda) {
    for (double lambda : {1e-3, 0.05, 0.7, 4.0, 30.0, 64.0, 65.0, 500.0}) {
        const int n = 200000;
        double sum = 0, sum_sq = 0;
        for (int i = 0; i < n; ++i) {
            const double k = GlintField::poisson(lambda, (i + 0.5) / n);  // stratified: the exact distribution
            sum += k;
            sum_sq += k * k;
        }
        const double mean = sum / n, var = sum_sq / n - mean * mean;
        // Stratified quantiles: errors of O(1/n) per quantile, plus the normal tail above 64.
        EXPECT_NEAR(mean, lambda, 1e-3 * lambda + 2.0 / n) << "lambda " << lambda;
        EXPECT_NEAR(var, lambda, 0.01 * lambda + 4.0 / n) << "lambda " << lambda;
    }
}

// E[S] = 1 at every half vector: over many footprints (positions) of a
// surface, the glinting lobe's mean is the smooth lobe, for the peak and the
// tail of the lobe, blended footprint levels, every orientation and far from
// the origin. Positions are spread so widely that no two samples share a
// footprint cell (samples are independent: the s.e. is honest).
TEST(Glints, MultiplierAveragesToOneAtEveryHalfVector) {
    for (float roughness : {0.45f, 1.0f}) {
        GlintField field(1e-3f, 1.0f, roughness * roughness);
        for (const glm::vec3& n : kNormals)
            for (float tilt : {0.0f, 0.3f, 1.0f})
                for (float footprint : {0.03f, 0.1f})
                    for (const glm::vec3 origin : {glm::vec3(0.2f, -0.1f, 0.3f), glm::vec3(1e3f, -2e3f, 5e2f)}) {
                        GlintCase s = setup(n, tilt, 0.4f, footprint);
                        field.set_sources({s.sun});
                        media::Rng rng(media::mix_seed(uint64_t(tilt * 100), uint64_t(footprint * 1e5)));
                        const int count = 100000;
                        double sum = 0, sum_sq = 0;
                        for (int i = 0; i < count; ++i) {
                            s.hit.p = point_on_plane(origin, n, rng, 2e4f * footprint);
                            const double v = field.multiplier(s.hit, s.wo_local, s.sun_local);
                            sum += v;
                            sum_sq += v * v;
                        }
                        const double mean = sum / count;
                        const double se = std::sqrt(std::max(sum_sq / count - mean * mean, 0.0) / count);
                        EXPECT_GT(se, 0) << "no glints at all: roughness " << roughness << " tilt " << tilt;
                        EXPECT_NEAR(mean, 1.0, 4.5 * se) << "roughness " << roughness << " tilt " << tilt
                                                         << " footprint " << footprint << " origin x " << origin.x;
                    }
    }
}

// The contrast follows from the facet count: a lattice cell of N facets
// holds a Poisson number with mean lambda = N x (fraction of facets in the
// half vector's bin), so at an integer level (footprint 2^L facet widths,
// seen from straight above) the trilinear blend of the cell counts has
// Var(S) = E[sum w^2] / lambda = (2/3)^3 / lambda over an oblique surface.
TEST(Glints, VarianceIsSetByTheExpectedFacetCount) {
    const float d = 1e-3f, alpha = 1.0f;
    GlintField field(d, 1.0f, alpha);
    const glm::vec3 n = kNormals[6];
    for (int level : {4, 6, 8}) {
        GlintCase s = setup(n, 0.2f, 0.2f, std::ldexp(d, level));
        s.wo_local = glm::vec3(0, 0, 1);  // straight above: the footprint's area is footprint^2 = (2^L d)^2
        const glm::vec3 m(std::sin(0.2f), 0, std::cos(0.2f));
        s.sun_local = 2 * glm::dot(s.wo_local, m) * m - s.wo_local;
        s.sun.dir = glm::normalize(Frame(n).to_world(s.sun_local));
        field.set_sources({s.sun});
        const double lambda = std::ldexp(1.0, 2 * level) * field.bin(glm::normalize(s.wo_local + s.sun_local),
                                                                     field.bin_side(s.sun)).lambda_per_facet;
        media::Rng rng(7 + uint64_t(level));
        const int count = 200000;
        double sum = 0, sum_sq = 0;
        for (int i = 0; i < count; ++i) {
            s.hit.p = point_on_plane(glm::vec3(0.0f), n, rng, 5000 * s.hit.footprint);
            const double v = field.multiplier(s.hit, s.wo_local, s.sun_local);
            sum += v;
            sum_sq += v * v;
        }
        const double mean = sum / count, var = sum_sq / count - mean * mean;
        // Sample variance of a Poisson/lambda: relative s.e. ~ sqrt((1/lambda + 2) / count).
        const double rel_se = std::sqrt((1 / lambda + 2) / count);
        EXPECT_NEAR(var * lambda / (8.0 / 27.0), 1.0, 5 * rel_se) << "level " << level << " lambda " << lambda;
    }
}

TEST(Glints, OnlyInTheSunWithAFootprintAndFixedOnTheSurface) {
    GlintField field(1e-3f, 1.0f, 1.0f);
    GlintCase s = setup({0, 1, 0}, 0.5f, 0.3f, 0.1f);  // ~1e4 facets a footprint: a glint in ~1 of 20
    field.set_sources({s.sun});
    media::Rng rng(3);
    int differ = 0;
    float first = -1;
    for (int i = 0; i < 2000; ++i) {
        s.hit.p = point_on_plane(glm::vec3(0.0f), s.hit.ns, rng, 100.0f);
        const float v = field.multiplier(s.hit, s.wo_local, s.sun_local);
        EXPECT_EQ(v, field.multiplier(s.hit, s.wo_local, s.sun_local)) << "not a fixed pattern";
        if (first < 0) first = v;
        differ += v != first;
        // Outside the sun's disc (2 radii away): the smooth lobe.
        const glm::vec3 off = glm::normalize(s.sun_local + glm::vec3(0, 2.5f * kSunRadius, 0));
        EXPECT_EQ(field.multiplier(s.hit, s.wo_local, off), 1.0f);
        // No footprint (after a rough bounce): the smooth lobe.
        SurfaceHit wide = s.hit;
        wide.footprint = 0;
        EXPECT_EQ(field.multiplier(wide, s.wo_local, s.sun_local), 1.0f);
    }
    EXPECT_GT(differ, 0) << "the pattern never changed across the surface";
    GlintField smooth(1e-3f, 0.0f, 1.0f);
    smooth.set_sources({s.sun});
    EXPECT_EQ(smooth.multiplier(s.hit, s.wo_local, s.sun_local), 1.0f) << "sparkle 0 must be the smooth lobe";
}

// The lobe's albedo is unchanged on average: through the snow material's
// own sample() (what a path does at the surface), the energy reflected into
// a sun disc, averaged over the surface, is what the smooth lobe reflects
// there; the default material glints (sparkle on by default).
TEST(Glints, SnowLobeAlbedoIntoTheSunIsUnchangedOnAverage) {
    const MaterialType* type = find_material_type("snow");
    ASSERT_NE(type, nullptr);
    for (float cos_o : {0.9f, 0.5f, 0.2f}) {
        ParamSet p = default_params(type->params);
        MaterialContext ctx;
        ctx.name = "snow";
        auto glinting = type->create(p, ctx);
        ParamSet q = p;
        q.set("sparkle", 0.0);
        q.explicit_names.push_back("sparkle");
        auto smooth = type->create(q, ctx);
        // A big sun (5 deg radius) so that BSDF samples land in it often.
        const glm::vec3 n(0, 1, 0), wo(std::sqrt(1 - cos_o * cos_o), 0, cos_o);
        const glm::vec3 mirror(-wo.x, 0, wo.z);
        MaterialBinding b;
        b.suns.push_back({glm::normalize(Frame(n).to_world(mirror)), 5.0f * kPi / 180});
        glinting->bind(b);
        smooth->bind(b);
        const float cos_sun = std::cos(b.suns[0].half_angle);
        SurfaceHit h;
        h.ns = h.ng = n;
        h.footprint = 2e-3f;  // a few facets: strong glints
        media::Rng rng(11);
        const int count = 400000;
        double sum_g = 0, sq_g = 0, sum_s = 0, sq_s = 0;
        int in_sun = 0, glinting_samples = 0;
        for (int i = 0; i < count; ++i) {
            h.p = point_on_plane(glm::vec3(3.0f, 0.0f, -2.0f), n, rng, 200.0f);
            const float uc = float(rng.uniform());
            const glm::vec2 u(float(rng.uniform()), float(rng.uniform()));
            BSDFSample sg, ss;
            ASSERT_TRUE(glinting->sample(h, wo, uc, u, &sg));
            ASSERT_TRUE(smooth->sample(h, wo, uc, u, &ss));
            const double g = sg.wi.z > 0 && glm::dot(sg.wi, mirror) >= cos_sun ? sg.weight.x : 0.0;
            const double s = ss.wi.z > 0 && glm::dot(ss.wi, mirror) >= cos_sun ? ss.weight.x : 0.0;
            sum_g += g, sq_g += g * g, sum_s += s, sq_s += s * s;
            if (s > 0) {
                ++in_sun;
                glinting_samples += std::abs(g - s) > 0.1 * s;  // a facet count away from its mean
            }
        }
        const double mg = sum_g / count, ms = sum_s / count;
        const double se_g = std::sqrt((sq_g / count - mg * mg) / count), se_s = std::sqrt((sq_s / count - ms * ms) / count);
        EXPECT_GT(ms, 0) << "no sample reflected into the sun";
        EXPECT_NEAR(mg, ms, 4 * std::sqrt(se_g * se_g + se_s * se_s)) << "cos_o " << cos_o;
        // Glints: the same mean, but the weight into the sun is a facet count
        // over its mean, not 1 (a footprint of a few facets: most counts differ).
        EXPECT_GT(glinting_samples, in_sun / 2) << "the default material shows no glints (cos_o " << cos_o << "): "
                                                << glinting_samples << " of " << in_sun;
    }
}
