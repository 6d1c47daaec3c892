// CubeMap (the baked sky's storage and sampling, cube_map.h): texels sit
// where the mapping says (seams and axes included), texel solid angles tile
// the sphere, the sampling density is normalised and is the one lookups
// report, sample() follows pdf() (χ² over the sampling blocks), importance
// and uniform sampling agree with the exact texel sum, and the Preetham sky's
// mean luminance agrees with an equal-area bake of the same sky.
#include "chi_square.h"
#include "snowfx/common/constants.h"
#include "render/lights/cube_map.h"
#include "render/perf/half_float.h"
#include "render/lights/light.h"
#include "render/lights/light_sky.h"
#include "render/sampling/sampling.h"
#include "scene/param_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <pmmintrin.h>
#include <xmmintrin.h>
#include <stdexcept>
#include <string>
#include <utility>
#include <memory>
#include <vector>

using namespace snowfx;
using namespace snowfx::render;
using snowfx::test::gamma_q;

namespace {

constexpr double kPiD = snowfx::common::kPi;

// Sun at 20° elevation, a little ground light: the horizon and the
// circumsolar peak are both in the map.
const glm::vec3 kSun = glm::normalize(glm::vec3(0.6f, std::tan(20 * float(kPiD) / 180), -0.8f));
PreethamSky test_sky() { return PreethamSky(kSun, 3.0f, 1.0f, glm::vec3(0.02f, 0.02f, 0.015f)); }

glm::vec3 uniform_direction(std::mt19937& rng) {
    std::uniform_real_distribution<float> U(0, 1);
    const float z = 1 - 2 * U(rng), r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * float(kPiD) * U(rng);
    return {r * std::cos(phi), z, r * std::sin(phi)};
}

struct Mean {
    double sum = 0, sum2 = 0;
    int n = 0;
    void add(double v) { sum += v; sum2 += v * v; ++n; }
    double mean() const { return sum / n; }
    double se() const { return std::sqrt(std::max(0.0, sum2 / n - mean() * mean()) / (n - 1)); }
};

// Mean luminance of an equal-area bake (w × h, rows uniform in cos θ) of
// `sky`: every texel spans the same solid angle, so the mean is the average.
double equal_area_mean_luminance(const PreethamSky& sky, int w, int h) {
    double sum = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float z = 1 - 2 * (y + 0.5f) / h, r = std::sqrt(1 - z * z), phi = 2 * float(kPiD) * (x + 0.5f) / w;
            sum += luminance(sky(glm::vec3(r * std::sin(phi), z, r * std::cos(phi))));
        }
    return sum / (double(w) * h);
}

}  // namespace

// The centre direction of every texel looks up that texel, and its radiance
// is the baked function's value there (within the half's rounding): storage
// and lookup agree on the texel order, on every face up to its seams.
TEST(CubeMap, TexelCentresRoundTrip) {
    const PreethamSky sky = test_sky();
    const CubeMap map(64, 4, sky);
    const int n = map.face_size();
    for (int f = 0; f < 6; ++f)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const glm::vec3 d = map.texel_centre(f, i, j);
                const CubeMap::Texel t = map.texel(d);
                ASSERT_TRUE(t.face == f && t.i == i && t.j == j)
                    << "texel " << f << "/" << i << "/" << j << " looked up as " << t.face << "/" << t.i << "/" << t.j;
                const glm::vec3 L = map.radiance(d), exact = sky(d);
                for (int c = 0; c < 3; ++c) ASSERT_NEAR(L[c], exact[c], std::ldexp(exact[c], -11) + 1e-12f);
            }
}

// ±axes fall on their face's centre; directions exactly on a seam (|x| = |y|)
// or a corner look up an edge texel of one of the faces meeting there.
TEST(CubeMap, AxesSeamsAndCorners) {
    const CubeMap map(64, 4, test_sky());
    const int n = map.face_size();
    const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int f = 0; f < 6; ++f) {
        const CubeMap::Texel t = map.texel(axes[f]);
        EXPECT_TRUE(t.face == f && t.i == n / 2 && t.j == n / 2) << "axis " << f << ": " << t.face << "/" << t.i << "/" << t.j;
    }
    auto on_edge = [&](const CubeMap::Texel& t) { return t.i == 0 || t.i == n - 1 || t.j == 0 || t.j == n - 1; };
    for (float sx : {-1.0f, 1.0f})
        for (float sy : {-1.0f, 1.0f})
            for (float t : {-0.9f, 0.0f, 0.3f}) {
                for (const glm::vec3& e : {glm::vec3(sx, sy, t), glm::vec3(t, sx, sy), glm::vec3(sy, t, sx)}) {
                    const glm::vec3 d = glm::normalize(e);
                    const CubeMap::Texel tx = map.texel(d);
                    EXPECT_TRUE(on_edge(tx)) << "seam direction " << d.x << ", " << d.y << ", " << d.z;
                    float p;
                    map.radiance_pdf(d, &p);
                    EXPECT_TRUE(std::isfinite(p));
                }
                const CubeMap::Texel corner = map.texel(glm::normalize(glm::vec3(sx, sy, 1)));
                EXPECT_TRUE((corner.i == 0 || corner.i == n - 1) && (corner.j == 0 || corner.j == n - 1));
            }
}

// The texels' exact solid angles tile the sphere: 4π over the six faces.
TEST(CubeMap, TexelSolidAnglesSumToTheSphere) {
    const CubeMap map(64, 4, test_sky());
    double sum = 0, smallest = 1, largest = 0;
    for (int j = 0; j < map.face_size(); ++j)
        for (int i = 0; i < map.face_size(); ++i) {
            const double w = map.texel_solid_angle(i, j);
            sum += 6 * w;
            smallest = std::min(smallest, w);
            largest = std::max(largest, w);
        }
    EXPECT_NEAR(sum, 4 * kPiD, 1e-9);
    // Centre texels are the largest, corner ones (1 + 2)^{3/2} ≈ 5.2 times smaller.
    EXPECT_NEAR(largest / smallest, std::pow(3.0, 1.5), 0.3);
}

// Each sample's density is the one a lookup of its direction reports and
// its radiance is the lookup's (up to the rounding of the face coordinates
// a lookup derives from the direction: radiance is interpolated between
// texel centres); the density integrates to 1 over the sphere.
TEST(CubeMap, SampleDensityMatchesLookupAndIsNormalised) {
    const CubeMap map(64, 4, test_sky());
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> U(0, 1);
    const int n = 200000;
    int pdf_mismatched = 0, radiance_mismatched = 0;
    double worst = 0;
    for (int i = 0; i < n; ++i) {
        float pdf;
        glm::vec3 L;
        const glm::vec3 d = map.sample({U(rng), U(rng)}, &pdf, &L);
        ASSERT_GT(pdf, 0.0f);
        ASSERT_NEAR(glm::length(d), 1.0f, 1e-5f);
        float p;
        const glm::vec3 Ld = map.radiance_pdf(d, &p);
        EXPECT_EQ(p, map.pdf(d));
        EXPECT_EQ(Ld, map.radiance(d));
        // A direction on a texel edge may round into its neighbour: rare.
        worst = std::max(worst, double(std::abs(p / pdf - 1)));
        pdf_mismatched += std::abs(p / pdf - 1) > 1e-5f;
        radiance_mismatched += glm::length(Ld - L) > 1e-4f * glm::length(L);
    }
    EXPECT_LT(pdf_mismatched, n / 1000) << pdf_mismatched << " of " << n << " samples: another density, worst " << worst;
    EXPECT_LT(radiance_mismatched, n / 1000) << radiance_mismatched << " of " << n << " samples look up another radiance";
    Mean norm;  // E_uniform[pdf · 4π] = ∫ pdf dω = 1
    for (int i = 0; i < n; ++i) norm.add(map.pdf(uniform_direction(rng)) * 4 * kPiD);
    EXPECT_NEAR(norm.mean(), 1.0, 4 * norm.se());
}

// Seen directly, the sky must not show its texels: radiance is continuous
// between texel centres. Along a row of one face (a from -0.9 to 0.9, away
// from the edges, in steps 1/312 of a texel) no step may change it by more
// than the step's share of the largest texel-to-texel difference on that row
// (times 2 for the interpolation's slope and the mapping); a nearest-texel
// lookup jumps by the whole difference at every texel edge.
TEST(CubeMap, RadianceIsContinuousBetweenTexelCentres) {
    const int n = 64;
    const CubeMap map(n, 4, test_sky());
    const int face = 4;  // +z: a = x / z, b = y / z
    const float b = 0.3f;
    const float texel = 2.0f / n, da = texel / 312;
    const int j = int((b + 1) / 2 * n);
    float texel_jump = 0;
    for (int i = 0; i + 1 < n; ++i)
        texel_jump = std::max(texel_jump, max_component(glm::abs(map.radiance(map.texel_centre(face, i + 1, j)) -
                                                                 map.radiance(map.texel_centre(face, i, j)))));
    ASSERT_GT(texel_jump, 0.0f) << "the test sky must vary along the row";
    float step_jump = 0;
    glm::vec3 prev = map.radiance(CubeMap::direction(face, -0.9f, b));
    for (float a = -0.9f + da; a <= 0.9f; a += da) {
        const glm::vec3 L = map.radiance(CubeMap::direction(face, a, b));
        step_jump = std::max(step_jump, max_component(glm::abs(L - prev)));
        prev = L;
    }
    EXPECT_LT(step_jump, 2 * (da / texel) * texel_jump) << "largest step " << step_jump << ", texel difference " << texel_jump;
}

// Nor its cube's edges: along an arc of elevation 20° from azimuth 25° to
// 65° (across the edge between the +z and +x faces at 45°, in steps of
// 1e-4 rad) no step may change the radiance by more than 5 % of what it
// changes over 0.03 rad (1.5 texels) there. A lookup clamped at each face's
// edge steps there by about a texel's difference.
TEST(CubeMap, RadianceIsContinuousAcrossCubeEdges) {
    const CubeMap map(64, 4, test_sky());
    const float el = 20 * float(kPiD) / 180, dphi = 1e-4f;
    auto dir = [&](float az) { return glm::vec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)); };
    const float az0 = 25 * float(kPiD) / 180, az1 = 65 * float(kPiD) / 180;
    ASSERT_NE(map.texel(dir(az0)).face, map.texel(dir(az1)).face) << "the arc must cross a cube edge";
    float step_jump = 0, texel_jump = 0;
    glm::vec3 prev = map.radiance(dir(az0));
    for (float az = az0 + dphi; az <= az1; az += dphi) {
        const glm::vec3 L = map.radiance(dir(az));
        step_jump = std::max(step_jump, max_component(glm::abs(L - prev)));
        texel_jump = std::max(texel_jump, max_component(glm::abs(map.radiance(dir(az + 0.03f)) - L)));
        prev = L;
    }
    ASSERT_GT(texel_jump, 0.0f) << "the test sky must vary along the arc";
    EXPECT_LT(step_jump, 0.05f * texel_jump) << "largest step " << step_jump << ", over 0.03 rad " << texel_jump;
}

// Black below a bright cap (y > 0.6, no texel or block boundary aligned to
// it): interpolated radiance reaches half a texel past the cap's last lit
// texels, and the density must reach there too (else light sampling alone
// would miss that light). Every uniformly drawn direction with radiance has
// a density.
TEST(CubeMap, DensityIsPositiveWhereverRadianceIs) {
    const CubeMap map(32, 4, [](const glm::vec3& d) { return d.y > 0.6f ? glm::vec3(5) : glm::vec3(0); });
    std::mt19937 rng(9);
    int lit = 0, lit_without_density = 0, rim = 0;
    for (int i = 0; i < 200000; ++i) {
        const glm::vec3 d = uniform_direction(rng);
        float pdf;
        const glm::vec3 L = map.radiance_pdf(d, &pdf);
        if (max_component(L) > 0) {
            ++lit;
            lit_without_density += !(pdf > 0);
            rim += d.y <= 0.6f;
        }
    }
    ASSERT_GT(rim, 100) << "the test needs lit directions outside the cap (the interpolation's reach)";
    EXPECT_EQ(lit_without_density, 0) << "of " << lit << " lit directions";
}

// A map of 12 decades of dynamic range: each block's density is stored as a
// half relative to the largest (the dim blocks' round to 0) and the CDF is
// built from the stored values, so sampling never lands where pdf() is 0,
// every sample's density is its lookup's, and the density still integrates
// to 1 (exact texel solid angles, no quadrature error).
TEST(CubeMap, DensitiesBelowTheHalfRangeAreNeverSampled) {
    const glm::vec3 cap = glm::normalize(glm::vec3(0.3f, 1, 0.2f));
    const CubeMap map(32, 4, [&](const glm::vec3& d) {
        const float c = glm::dot(d, cap);
        return glm::vec3(c > 0.95f ? 1e3f : c > 0 ? 1.0f : 1e-9f);
    });
    const int n = map.face_size();
    double integral = 0;
    int zero_texels = 0;
    for (int f = 0; f < 6; ++f)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const float p = map.pdf(map.texel_centre(f, i, j));
                // pdf() is the block density times |d[k]|^-3: integrate that
                // per texel with its exact solid angle by sub-sampling 8×8.
                double sum = 0;
                for (int sj = 0; sj < 8; ++sj)
                    for (int si = 0; si < 8; ++si) {
                        const float a = -1 + 2.0f * (i + (si + 0.5f) / 8) / n, b = -1 + 2.0f * (j + (sj + 0.5f) / 8) / n;
                        sum += map.pdf(CubeMap::direction(f, a, b)) * std::pow(1.0 + a * a + b * b, -1.5);
                    }
                integral += sum / 64 * (2.0 / n) * (2.0 / n);
                zero_texels += p == 0;
            }
    EXPECT_NEAR(integral, 1.0, 1e-4);
    ASSERT_GT(zero_texels, 0) << "the test needs blocks whose density rounds to 0";
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> U(0, 1);
    for (int s = 0; s < 100000; ++s) {
        float pdf;
        glm::vec3 L;
        const glm::vec3 d = map.sample({U(rng), U(rng)}, &pdf, &L);
        ASSERT_GT(pdf, 0.0f) << "sample " << s << " landed where the density is 0";
        ASSERT_GT(map.pdf(d), 0.0f);
        ASSERT_NEAR(map.pdf(d) / pdf, 1.0f, 1e-5f);
    }
}

// χ² goodness-of-fit of sample() against pdf() over the sampling blocks: the
// expected count of a block is n ∫ pdf dω over it, integrated in face
// coordinates (dω = da db / (1 + a² + b²)^{3/2}) from pdf() itself.
TEST(CubeMap, SamplesFollowThePdfChiSquare) {
    const CubeMap map(64, 4, test_sky());
    const int n = map.face_size(), B = map.sampling_block(), bps = n / B, nblocks = 6 * bps * bps;
    const int n_samples = 400000;
    std::vector<double> observed(size_t(nblocks), 0), expected(size_t(nblocks), 0);
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> U(0, 1);
    for (int s = 0; s < n_samples; ++s) {
        float pdf;
        glm::vec3 L;
        const CubeMap::Texel t = map.texel(map.sample({U(rng), U(rng)}, &pdf, &L));
        observed[size_t((t.face * bps + t.j / B) * bps + t.i / B)] += 1;
    }
    const int sub = 8;  // sub-points per texel side
    const double h = 2.0 / (n * sub);
    for (int f = 0; f < 6; ++f)
        for (int j = 0; j < n * sub; ++j)
            for (int i = 0; i < n * sub; ++i) {
                const double a = -1 + h * (i + 0.5), b = -1 + h * (j + 0.5);
                const double domega = h * h / std::pow(1 + a * a + b * b, 1.5);
                expected[size_t((f * bps + j / (sub * B)) * bps + i / (sub * B))] +=
                    n_samples * domega * map.pdf(CubeMap::direction(f, float(a), float(b)));
            }
    double chi2 = 0, pool_o = 0, pool_e = 0, total_e = 0;
    int dof = -1;
    for (int k = 0; k < nblocks; ++k) {
        total_e += expected[size_t(k)];
        if (expected[size_t(k)] < 5) { pool_o += observed[size_t(k)]; pool_e += expected[size_t(k)]; continue; }
        chi2 += (observed[size_t(k)] - expected[size_t(k)]) * (observed[size_t(k)] - expected[size_t(k)]) / expected[size_t(k)];
        ++dof;
    }
    EXPECT_NEAR(total_e / n_samples, 1.0, 1e-4);  // the pdf integrates to 1 (quadrature)
    if (pool_e >= 5) { chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e; ++dof; }
    else EXPECT_LE(pool_o, 10) << "samples where the pdf says there should be none";
    ASSERT_GT(dof, 100);
    EXPECT_GT(gamma_q(dof / 2.0, chi2 / 2.0), 1e-3) << "chi2 " << chi2 << " dof " << dof;
}

// ∫ L dω: exact texel sum (radiance · exact solid angle) = importance-sampled
// estimate = uniformly sampled estimate, within 4 standard errors.
TEST(CubeMap, ImportanceAndUniformSamplingAgreeWithTheTexelSum) {
    const CubeMap map(64, 4, test_sky());
    const int n = map.face_size();
    double exact = 0;
    for (int f = 0; f < 6; ++f)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) exact += map.radiance(map.texel_centre(f, i, j)).y * map.texel_solid_angle(i, j);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> U(0, 1);
    Mean importance, uniform;
    for (int i = 0; i < 200000; ++i) {
        float pdf;
        glm::vec3 L;
        map.sample({U(rng), U(rng)}, &pdf, &L);
        importance.add(L.y / pdf);
        uniform.add(map.radiance(uniform_direction(rng)).y * 4 * kPiD);
    }
    EXPECT_NEAR(importance.mean(), exact, 4 * importance.se());
    EXPECT_NEAR(uniform.mean(), exact, 4 * uniform.se());
    EXPECT_LT(importance.se(), uniform.se());  // the point of importance sampling
}

// The cube bake's mean luminance (the sky's power) agrees with the 256×128
// equal-area bake it replaced within their discretisation, bounded by how
// much each bake changes from half its resolution; the "sky" light's power
// is the cube bake's.
TEST(CubeMap, SkyMeanLuminanceAgreesWithTheEqualAreaBake) {
    const PreethamSky sky = test_sky();
    const double cube = CubeMap(64, 4, sky).mean_luminance(), cube_half = CubeMap(32, 4, sky).mean_luminance();
    const double ea = equal_area_mean_luminance(sky, 256, 128), ea_half = equal_area_mean_luminance(sky, 128, 64);
    EXPECT_NEAR(cube, ea, std::abs(cube - cube_half) + std::abs(ea - ea_half))
        << "cube " << cube << " (32: " << cube_half << "), equal area " << ea << " (128×64: " << ea_half << ")";

    const LightType* type = find_light_type("sky");
    ASSERT_TRUE(type);
    ParamSet p = default_params(type->params);
    p.set("model", std::string("preetham"));
    const auto light = type->create(p, LightContext{});  // no sun light: the sun at 45° towards +z
    const PreethamSky default_sky(glm::normalize(glm::vec3(0, 1, 1)), 3.0f, 1.0f, glm::vec3(0));
    const float R = 10;
    EXPECT_FLOAT_EQ(light->power(R), float(4 * kPiD * kPiD) * R * R * CubeMap(64, 4, default_sky).mean_luminance());
}

// The batched calls the wavefront makes (more lanes than one chunk of
// CubeMap::kBatch) give exactly the single calls' results, through the
// map and through the sky light's Light::sample_many / le_pdf_many.
TEST(CubeMap, BatchedSamplesAndLookupsEqualSingleCalls) {
    const CubeMap map(64, 4, test_sky());
    const int n = 3 * CubeMap::kBatch + 17;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> U(0, 1);
    std::vector<glm::vec2> u(n);
    std::vector<glm::vec3> dirs(n), L(n), dirs_b(n), L_b(n);
    std::vector<float> pdf(n), pdf_b(n);
    for (int k = 0; k < n; ++k) {
        u[size_t(k)] = {U(rng), U(rng)};
        dirs[size_t(k)] = map.sample(u[size_t(k)], &pdf[size_t(k)], &L[size_t(k)]);
    }
    map.sample_many(n, u.data(), dirs_b.data(), pdf_b.data(), L_b.data());
    for (int k = 0; k < n; ++k) {
        ASSERT_EQ(dirs_b[size_t(k)], dirs[size_t(k)]) << k;
        ASSERT_EQ(pdf_b[size_t(k)], pdf[size_t(k)]) << k;
        ASSERT_EQ(L_b[size_t(k)], L[size_t(k)]) << k;
    }
    for (int k = 0; k < n; ++k) dirs[size_t(k)] = uniform_direction(rng);
    // Ties between axes (cube edges and corners) and the axes themselves:
    // the batch breaks ties as locate() does.
    int tie = 0;
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
                if (x || y || z) dirs[size_t(5 + 2 * tie++)] = glm::normalize(glm::vec3(x, y, z));
    map.radiance_pdf_many(n, dirs.data(), L_b.data(), pdf_b.data());
    for (int k = 0; k < n; ++k) {
        float p;
        ASSERT_EQ(L_b[size_t(k)], map.radiance_pdf(dirs[size_t(k)], &p)) << k;
        ASSERT_EQ(pdf_b[size_t(k)], p) << k;
    }

    const LightType* type = find_light_type("sky");
    ASSERT_TRUE(type);
    ParamSet params = default_params(type->params);
    params.set("model", std::string("preetham"));
    const auto light = type->create(params, LightContext{});
    SurfaceHit ref;
    std::vector<const SurfaceHit*> refs(n, &ref);
    std::vector<LightSample> batch(n), single(n);
    std::vector<LightSample*> out(n);
    for (int k = 0; k < n; ++k) out[size_t(k)] = &batch[size_t(k)];
    light->sample_many(n, refs.data(), u.data(), out.data());
    for (int k = 0; k < n; ++k) {
        const bool single_ok = light->sample(ref, u[size_t(k)], &single[size_t(k)]);
        ASSERT_EQ(batch[size_t(k)].pdf > 0, single_ok) << k;  // a failed sample is marked by pdf 0
        if (!single_ok) continue;
        ASSERT_EQ(batch[size_t(k)].wi, single[size_t(k)].wi) << k;
        ASSERT_EQ(batch[size_t(k)].pdf, single[size_t(k)].pdf) << k;
        ASSERT_EQ(batch[size_t(k)].L, single[size_t(k)].L) << k;
        ASSERT_EQ(batch[size_t(k)].infinite, single[size_t(k)].infinite) << k;
    }
    light->le_pdf_many(n, dirs.data(), L_b.data(), pdf_b.data());
    for (int k = 0; k < n; ++k) {
        float p;
        ASSERT_EQ(L_b[size_t(k)], light->le_pdf(dirs[size_t(k)], &p)) << k;
        ASSERT_EQ(pdf_b[size_t(k)], p) << k;
    }
}

// Sizes the shifts cannot index are refused with a message, not mis-sampled.
TEST(CubeMap, RejectsSizesThatAreNotPowersOfTwo) {
    const PreethamSky sky = test_sky();
    for (auto [n, b] : {std::pair{48, 4}, std::pair{64, 3}, std::pair{8, 16}, std::pair{0, 1}}) {
        try {
            CubeMap(n, b, sky);
            ADD_FAILURE() << "face " << n << ", block " << b << " accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("powers of two"), std::string::npos) << e.what();
        }
    }
}

// Texels are read four halves at a time (F16C where the build has it). The
// render threads flush denormals to zero; the stored radiances include half
// subnormals (dim texels relative to the map's maximum), which must still
// read as their exact values: every half in [0, 1], in each of the four
// positions, under FTZ/DAZ, against the integer conversion.
TEST(CubeMap, FourHalfConversionIsExactUnderFlushToZero) {
    const unsigned csr = _mm_getcsr();
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    int mismatched = 0;
    for (uint32_t h = 0; h <= 0x3C00u; ++h)
        for (int lane = 0; lane < 4; ++lane) {
            const half4::f4 v = half4::to_float(uint64_t(h) << (16 * lane) | uint64_t(0x3C00u) << (16 * ((lane + 1) % 4)));
            mismatched += v[lane] != half_to_float(h) || v[(lane + 1) % 4] != 1.0f;
        }
    _mm_setcsr(csr);
    EXPECT_EQ(mismatched, 0);
    EXPECT_GT(half_to_float(1), 0.0f);  // the smallest subnormal half is not zero
}
