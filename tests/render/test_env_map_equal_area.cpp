// EnvironmentMap's equal-area mapping (rows uniform in cos θ, used by the
// baked sky): texels sit where the mapping says, the sampling density is a
// normalised density consistent with lookups, and importance sampling,
// uniform sampling and the exact texel sum agree on ∫ L dω within their
// measured standard errors.
#include "render/env_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace snowfx;
using namespace snowfx::render;

namespace {

constexpr float kPiF = 3.14159265358979f;

// A sky-like map: bright lobe near one direction, smooth gradient, dimmer ground.
Image sky_like(int w, int h) {
    Image img;
    img.width = w;
    img.height = h;
    img.rgb.resize(size_t(w) * h * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float z = 1 - 2 * (y + 0.5f) / h, phi = 2 * kPiF * (x + 0.5f) / w;
            const float v = z > 0 ? 0.2f + 5.0f * std::exp(8.0f * (std::cos(phi - 1.0f) * std::sqrt(1 - z * z) - 1)) : 0.02f;
            for (int c = 0; c < 3; ++c) img.rgb[3 * (size_t(y) * w + x) + c] = v * (1 + 0.2f * c);
        }
    return img;
}

glm::vec3 direction(float z, float phi) {
    const float r = std::sqrt(std::max(0.0f, 1 - z * z));
    return {r * std::sin(phi), z, r * std::cos(phi)};
}

struct Mean {
    double sum = 0, sum2 = 0;
    int n = 0;
    void add(double v) { sum += v; sum2 += v * v; ++n; }
    double mean() const { return sum / n; }
    double se() const { return std::sqrt(std::max(0.0, sum2 / n - mean() * mean()) / (n - 1)); }
};

}  // namespace

// The centre of texel (x, y) is the direction with cos θ = 1 - 2 (y + 0.5) / h
// and φ = 2π (x + 0.5) / w: its lookup returns that texel's radiance.
TEST(EnvironmentMapEqualArea, TexelCentresLookUpTheirTexel) {
    const Image img = sky_like(64, 32);
    const EnvironmentMap map(img, 0.0f, true, 4, EnvironmentMap::Storage::Float, EnvironmentMap::Mapping::EqualArea);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const glm::vec3 d = direction(1 - 2 * (y + 0.5f) / img.height, 2 * kPiF * (x + 0.5f) / img.width);
            EXPECT_EQ(map.radiance(d), img.texel(x, y)) << "texel " << x << ", " << y;
        }
}

// Each sample's density is the one a lookup of its direction reports, and
// its radiance is the lookup's; the density integrates to 1 over the sphere.
TEST(EnvironmentMapEqualArea, SampleDensityMatchesLookupAndIsNormalised) {
    const Image img = sky_like(64, 32);
    const EnvironmentMap map(img, 0.4f, true, 4, EnvironmentMap::Storage::Half, EnvironmentMap::Mapping::EqualArea);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> U(0, 1);
    int mismatched = 0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        float pdf;
        glm::vec3 L;
        const glm::vec3 d = map.sample({U(rng), U(rng)}, &pdf, &L);
        ASSERT_GT(pdf, 0.0f);
        ASSERT_NEAR(glm::length(d), 1.0f, 1e-5f);
        float p;
        const glm::vec3 Ld = map.radiance_pdf(d, &p);
        // A direction on a texel boundary may round into its neighbour: rare.
        // (The sample's density is the product of its CDF steps, the lookup's
        // the stored bin density: equal up to float rounding.)
        if (std::abs(p / pdf - 1) > 1e-5f || Ld != L) ++mismatched;
    }
    EXPECT_LT(mismatched, n / 1000) << mismatched << " of " << n << " samples look up another texel";
    Mean norm;  // E_uniform[pdf · 4π] = ∫ pdf dω = 1
    for (int i = 0; i < n; ++i) norm.add(map.pdf(direction(1 - 2 * U(rng), 2 * kPiF * U(rng))) * 4 * kPiF);
    EXPECT_NEAR(norm.mean(), 1.0, 4 * norm.se());
}

// ∫ L dω: exact texel sum (each texel spans 4π / (w h)) = importance-sampled
// estimate = uniformly sampled estimate, within 4 standard errors.
TEST(EnvironmentMapEqualArea, ImportanceAndUniformSamplingAgreeWithTheTexelSum) {
    const Image img = sky_like(128, 64);
    const EnvironmentMap map(img, 0.0f, true, 4, EnvironmentMap::Storage::Float, EnvironmentMap::Mapping::EqualArea);
    double exact = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) exact += img.texel(x, y).y;
    exact *= 4 * kPiF / (img.width * img.height);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> U(0, 1);
    Mean importance, uniform;
    for (int i = 0; i < 200000; ++i) {
        float pdf;
        glm::vec3 L;
        map.sample({U(rng), U(rng)}, &pdf, &L);
        importance.add(L.y / pdf);
        uniform.add(map.radiance(direction(1 - 2 * U(rng), 2 * kPiF * U(rng))).y * 4 * kPiF);
    }
    EXPECT_NEAR(importance.mean(), exact, 4 * importance.se());
    EXPECT_NEAR(uniform.mean(), exact, 4 * uniform.se());
    EXPECT_LT(importance.se(), uniform.se());  // the point of importance sampling
}
