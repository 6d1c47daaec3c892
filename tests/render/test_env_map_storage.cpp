// EnvironmentMap's half-float storage (used by the sky) against float
// storage of the same image: identical sampling (directions and densities
// bit for bit) and radiance within the half's rounding (relative 2^-11 of
// each value, absolute 2^-25 of the map's maximum below the half's normal range).
#include "render/env_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace snowfx;
using namespace snowfx::render;

namespace {

// A smooth sky-like map over several decades, with a zero region (the ground).
Image test_image() {
    Image img;
    img.width = 64;
    img.height = 32;
    img.rgb.resize(size_t(img.width) * img.height * 3);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const float v = y >= 24 ? 0.0f : 3.0f * std::exp(-0.5f * y) * (1 + 0.5f * std::sin(0.3f * x + c));
                img.rgb[3 * (size_t(y) * img.width + x) + c] = v;
            }
    return img;
}

float max_value(const Image& img) {
    float m = 0;
    for (float v : img.rgb) m = std::max(m, v);
    return m;
}

void expect_half_close(const glm::vec3& half, const glm::vec3& exact, float map_max) {
    for (int c = 0; c < 3; ++c)
        EXPECT_LE(std::abs(half[c] - exact[c]), std::max(std::ldexp(exact[c], -11), std::ldexp(map_max, -25)) * 1.0001f)
            << "channel " << c << ": half " << half[c] << " float " << exact[c];
}

}  // namespace

TEST(EnvironmentMapStorage, HalfRadianceWithinRoundingAndSameDensities) {
    const Image img = test_image();
    const float m = max_value(img);
    const EnvironmentMap exact(img, 0.3f, true, 4, EnvironmentMap::Storage::Float);
    const EnvironmentMap half(img, 0.3f, true, 4, EnvironmentMap::Storage::Half);
    EXPECT_EQ(exact.mean_luminance(), half.mean_luminance());
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> U(0, 1);
    int zero = 0;
    for (int i = 0; i < 20000; ++i) {
        const float z = 1 - 2 * U(rng), r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 6.2831853f * U(rng);
        const glm::vec3 d{r * std::cos(phi), z, r * std::sin(phi)};
        float pe, ph;
        const glm::vec3 Le = exact.radiance_pdf(d, &pe), Lh = half.radiance_pdf(d, &ph);
        EXPECT_EQ(pe, ph);
        EXPECT_EQ(exact.pdf(d), half.pdf(d));
        expect_half_close(Lh, Le, m);
        zero += Le.x == 0;
        if (Le.x == 0) {
            EXPECT_EQ(Lh.x, 0.0f);
        }
    }
    EXPECT_GT(zero, 1000);  // the zero rows were looked up
}

TEST(EnvironmentMapStorage, HalfSamplingIsTheFloatSampling) {
    const Image img = test_image();
    const float m = max_value(img);
    const EnvironmentMap exact(img, 0.0f, true, 4, EnvironmentMap::Storage::Float);
    const EnvironmentMap half(img, 0.0f, true, 4, EnvironmentMap::Storage::Half);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> U(0, 1);
    for (int i = 0; i < 20000; ++i) {
        const glm::vec2 u(U(rng), U(rng));
        float pe, ph;
        glm::vec3 Le, Lh;
        const glm::vec3 de = exact.sample(u, &pe, &Le), dh = half.sample(u, &ph, &Lh);
        EXPECT_EQ(de, dh);
        EXPECT_EQ(pe, ph);
        expect_half_close(Lh, Le, m);
        // The sample's radiance is what a ray escaping along it would see.
        float p;
        const glm::vec3 L = half.radiance_pdf(dh, &p);
        // (sin θ from the direction vs from θ: agree to ~1e-4 near the poles).
        if (pe > 0) {
            EXPECT_NEAR(p / pe, 1.0f, 1e-3f) << "direction " << i;
        }
        expect_half_close(L, Le, m);
    }
}
