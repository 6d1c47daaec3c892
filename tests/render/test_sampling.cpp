// Sampler stratification and determinism; pixel filter distributions;
// textures (image through OCIO, Perlin noise).
#include "render/sampling/filter.h"
#include "render/sampling/sampler.h"
#include "render/materials/texture.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <set>

using namespace snowfx;
using namespace snowfx::render;

TEST(Sampler, OwenScrambledSobolPairsAreZeroTwoNets) {
    // Any 16 consecutive samples from index 0: every elementary interval of
    // area 1/16 (1×16, 2×8, 4×4, 8×2, 16×1) holds exactly one point.
    for (uint32_t dim_pairs = 0; dim_pairs < 5; ++dim_pairs) {
        std::vector<glm::vec2> pts;
        for (uint32_t i = 0; i < 16; ++i) {
            Sampler s(3, 5, i, 42);
            for (uint32_t d = 0; d < dim_pairs; ++d) s.get2d();
            pts.push_back(s.get2d());
        }
        for (int bx = 1; bx <= 16; bx *= 2) {
            const int by = 16 / bx;
            std::set<int> cells;
            for (auto& p : pts) cells.insert(int(p.x * bx) * by + int(p.y * by));
            EXPECT_EQ(cells.size(), 16u) << "dimension pair " << dim_pairs << " intervals " << bx << "x" << by;
        }
    }
}

// The film pair and its third coordinate (the shutter time) are one
// Owen-scrambled 3D Sobol net: in 2^m consecutive samples every elementary
// box of volume 2^(1−m) holds exactly 2 points (t = 1), for every pixel.
TEST(Sampler, FilmAndShutterTimeFormAThreeDimensionalNet) {
    for (uint32_t px : {0u, 7u, 1000u})
        for (int m : {4, 6, 8}) {
            const uint32_t n = 1u << m;
            std::vector<glm::vec3> pts;
            for (uint32_t i = 0; i < n; ++i) {
                Sampler s(px, 3 * px + 1, i, 99);
                const glm::vec2 xy = s.get2d();
                pts.push_back({xy.x, xy.y, s.get_third(0)});
                EXPECT_EQ(s.dimension(), 2u) << "get_third draws no dimension";
            }
            for (int a = 0; a <= m - 1; ++a)
                for (int b = 0; a + b <= m - 1; ++b) {
                    const int c = m - 1 - a - b;
                    std::vector<int> count(size_t(1) << (m - 1), 0);
                    for (const glm::vec3& p : pts)
                        ++count[(size_t(p.x * (1 << a)) << (b + c)) | (size_t(p.y * (1 << b)) << c) | size_t(p.z * (1 << c))];
                    for (int k : count) ASSERT_EQ(k, 2) << "pixel " << px << " m " << m << " box 2^-" << a << " x 2^-" << b << " x 2^-" << c;
                }
        }
}

// What that buys: a disc of radius 0.5 px streaking 4 px across a pixel
// during the shutter covers exactly πr²/4 of its pixel-time. In (x, t) its
// coverage is a diagonal band, which the joint (x, y, t) net samples evenly:
// over 4000 pixels at 64 samples the estimate's mean squared error is well
// below that of a time from its own padded dimension (measured: 0.39×; for
// a disc of radius 0.05 px, far smaller than a stratum, both are alike);
// both are unbiased.
TEST(Sampler, JointShutterTimeConvergesFasterOnAStreak) {
    const double r = 0.5, travel = 4, exact = snowfx::common::kPi * r * r / travel;
    double se_joint = 0, se_padded = 0, sum_joint = 0, sum_padded = 0;
    const int pixels = 4000, spp = 64;
    for (int p = 0; p < pixels; ++p) {
        int hit_joint = 0, hit_padded = 0;
        for (int i = 0; i < spp; ++i) {
            Sampler s(uint32_t(p % 64), uint32_t(p / 64), uint32_t(i), 5);
            const glm::vec2 xy = s.get2d();
            const float t_joint = s.get_third(0);
            s.skip(2);  // the lens
            const float t_padded = s.get1d();
            auto covered = [&](float t) {
                const double cx = 0.5 - travel / 2 + travel * t, dx = xy.x - cx, dy = xy.y - 0.5;
                return dx * dx + dy * dy < r * r;
            };
            hit_joint += covered(t_joint);
            hit_padded += covered(t_padded);
        }
        const double ej = double(hit_joint) / spp - exact, ep = double(hit_padded) / spp - exact;
        se_joint += ej * ej;
        se_padded += ep * ep;
        sum_joint += ej;
        sum_padded += ep;
    }
    const double mse_joint = se_joint / pixels, mse_padded = se_padded / pixels;
    EXPECT_LT(mse_joint, 0.6 * mse_padded) << "MSE joint " << mse_joint << " padded " << mse_padded;
    // Unbiased: the mean error is within 4 standard errors of 0.
    EXPECT_LT(std::abs(sum_joint / pixels), 4 * std::sqrt(mse_joint / pixels));
    EXPECT_LT(std::abs(sum_padded / pixels), 4 * std::sqrt(mse_padded / pixels));
}

TEST(Sampler, DeterministicAndDecorrelatedAcrossPixels) {
    Sampler a(10, 20, 7, 1), b(10, 20, 7, 1), c(11, 20, 7, 1);
    for (int i = 0; i < 50; ++i) {
        const float x = a.get1d();
        EXPECT_EQ(x, b.get1d());
        EXPECT_GE(x, 0.0f);
        EXPECT_LT(x, 1.0f);
    }
    // Mean over many pixels of one dimension is uniform.
    double sum = 0, sum2 = 0;
    const int n = 20000;
    for (int p = 0; p < n; ++p) {
        Sampler s(uint32_t(p % 200), uint32_t(p / 200), 0, 9);
        const float u = s.get1d();
        sum += u;
        sum2 += u * u;
    }
    EXPECT_NEAR(sum / n, 0.5, 4 * std::sqrt(1.0 / 12 / n));
    EXPECT_NEAR(sum2 / n, 1.0 / 3, 4 * std::sqrt(4.0 / 45 / n));
    bool differs = false;
    Sampler a2(10, 20, 7, 1);
    for (int i = 0; i < 8; ++i) differs |= a2.get1d() != c.get1d();
    EXPECT_TRUE(differs);
}

TEST(Sampler, ReplicasAreInterleavedIndependentlyScrambledNets) {
    // K = 4 replicas over 64 samples: sample s is point s / 4 of replica s % 4.
    const uint32_t K = 4;
    std::vector<std::vector<glm::vec2>> replica(K);
    for (uint32_t s = 0; s < 64; ++s) {
        Sampler a(3, 5, s, 42, K);
        EXPECT_EQ(a.replica_of(s), s % K);
        a.get1d();
        replica[s % K].push_back(a.get2d());
    }
    // Each replica alone is a (0,2)-net: its 16 points fill every elementary interval of area 1/16.
    for (uint32_t r = 0; r < K; ++r)
        for (int bx = 1; bx <= 16; bx *= 2) {
            std::set<int> cells;
            for (auto& p : replica[r]) cells.insert(int(p.x * bx) * (16 / bx) + int(p.y * (16 / bx)));
            EXPECT_EQ(cells.size(), 16u) << "replica " << r << " intervals " << bx << "x" << 16 / bx;
        }
    // Replica 0 is the sequence of a sampler without replicas.
    for (uint32_t i = 0; i < 16; ++i) {
        Sampler plain(3, 5, i, 42);
        plain.get1d();
        EXPECT_EQ(plain.get2d(), replica[0][i]);
    }
    // The replicas are scrambled independently: their points differ.
    for (uint32_t r = 1; r < K; ++r) EXPECT_NE(replica[r], replica[0]) << r;
}

TEST(Filter, OffsetsFollowTheFilterProfile) {
    const int n = 100000;
    for (const char* name : {"box", "gaussian", "blackman_harris"}) {
        const Filter f(name, 1.5f);
        // Second moment of the normalised 1D profile, by quadrature.
        double w = 0, m2 = 0;
        for (int i = 0; i < 3000; ++i) {
            const double x = -1.5 + 3.0 * (i + 0.5) / 3000;
            w += f.evaluate(float(x));
            m2 += f.evaluate(float(x)) * x * x;
        }
        const double var = m2 / w;
        double s2 = 0, s4 = 0;
        Sampler s(0, 0, 0, 3);
        for (int i = 0; i < n; ++i) {
            s.start_sample(uint32_t(i));
            const glm::vec2 o = f.sample(s.get2d());
            ASSERT_LE(std::abs(o.x), 1.5f);
            ASSERT_LE(std::abs(o.y), 1.5f);
            s2 += o.x * o.x;
            s4 += double(o.x) * o.x * o.x * o.x;
        }
        const double mean2 = s2 / n, se = std::sqrt((s4 / n - mean2 * mean2) / n);
        EXPECT_NEAR(mean2, var, 4 * se + 1e-4) << name;
    }
    EXPECT_THROW(Filter("mitchell", 1), std::invalid_argument);
}

TEST(Texture, ImageIsDecodedToLinearThroughOcio) {
    // 2×1 sRGB PNG: 118 -> ~0.18 linear, 255 -> 1.
    const std::string path = std::string(SNOWFX_TEST_TMP) + "/tex.png";
    const uint8_t px[6] = {118, 118, 118, 255, 255, 255};
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(2, 1, 3, OIIO::TypeDesc::UINT8);
    ASSERT_TRUE(out->open(path, spec) && out->write_image(OIIO::TypeDesc::UINT8, px) && out->close());
    TextureDesc d;
    d.kind = "image";
    d.path = path;
    d.colorspace = "sRGB";
    auto tex = make_texture(d, nullptr);
    SurfaceHit h;
    h.uv = {0.25f, 0.5f};  // centre of texel 0
    EXPECT_NEAR(tex->eval(h).x, 0.1812f, 2e-3f);
    h.uv = {0.75f, 0.5f};
    EXPECT_NEAR(tex->eval(h).y, 1.0f, 1e-4f);
    d.path = "/nonexistent.png";
    try {
        make_texture(d, nullptr);
        FAIL();
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent.png"), std::string::npos);
    }
}

TEST(Texture, PerlinNoiseColourStaysBetweenItsColoursAndVaries) {
    TextureDesc d;
    d.kind = "noise";
    d.frequency = 3;
    d.seed = 5;
    auto tex = make_texture(d, nullptr);
    SurfaceHit h;
    float lo = 1, hi = 0;
    for (int i = 0; i < 1000; ++i) {
        h.p = glm::vec3(i * 0.037f, 0.3f, i * 0.011f);
        const glm::vec3 c = tex->eval(h);
        ASSERT_GE(c.x, float(std::min(d.color_a.x, d.color_b.x)) - 1e-6f);
        ASSERT_LE(c.x, float(std::max(d.color_a.x, d.color_b.x)) + 1e-6f);
        lo = std::min(lo, c.x);
        hi = std::max(hi, c.x);
    }
    EXPECT_GT(hi - lo, 0.3f * float(std::abs(d.color_b.x - d.color_a.x)));
    // Deterministic for a seed; a different seed gives a different field.
    h.p = glm::vec3(0.3f, 0.7f, 0.1f);
    TextureDesc d2 = d;
    d2.seed = 6;
    EXPECT_EQ(tex->eval(h).x, make_texture(d, nullptr)->eval(h).x);
    EXPECT_NE(tex->eval(h).x, make_texture(d2, nullptr)->eval(h).x);
}
