// What `snowfx flake` gets from the plugin (growth, mesh, image of every
// variation) is bit for bit the same on 1 and 2 threads: the growth, the
// raster and the image rows run under oneTBB, and their results must not
// depend on how the work was split.
#include "flakes/flake_prototypes.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>
#include <string>

using namespace snowfx::plugin;
using namespace snowfx::plugin::flakes;

namespace {

Output run(const FlakeSettings& s, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    Output out;
    append_flake_prototypes(s, nullptr, out);
    return out;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

}  // namespace

// Every kind of crystal the relief and mesh paths distinguish: a dendrite
// (age relief), a holed plate (hole filling under a small budget) and a
// γ = 0 sectored plate (freeze-time relief, noisy), each with a variation.
TEST(FlakeThreads, MeshAndImageIdenticalOnOneAndTwoThreads) {
    struct Case { const char* name; double alpha, beta, gamma, noise; int radius; int64_t budget; };
    const Case cases[] = {
        {"dendrite", 1.0, 0.4, 0.001, 0.0, 120, 4000},
        {"holed plate", 1.0, 0.9, 0.0001, 0.0, 80, 500},
        {"sectored plate, gamma 0", 1.0, 0.6, 0.0, 0.01, 80, 4000},
    };
    for (const Case& c : cases) {
        FlakeSettings s;
        s.growth.alpha = c.alpha;
        s.growth.beta = c.beta;
        s.growth.gamma = c.gamma;
        s.growth.noise = c.noise;
        s.growth.radius = c.radius;
        s.growth.seed = 7;
        s.count = 2;
        s.mesh.triangle_budget = c.budget;
        s.image_size = 96;
        const Output one = run(s, 1), two = run(s, 2);
        ASSERT_EQ(one.prototypes.size(), 2u) << c.name;
        ASSERT_EQ(two.prototypes.size(), 2u) << c.name;
        ASSERT_EQ(one.images.size(), 2u) << c.name;
        ASSERT_EQ(two.images.size(), 2u) << c.name;
        for (size_t k = 0; k < 2; ++k) {
            EXPECT_GT(one.prototypes[k].indices.size(), 0u) << c.name;
            EXPECT_TRUE(same_bits(one.prototypes[k].positions, two.prototypes[k].positions)) << c.name << ", flake " << k;
            EXPECT_TRUE(same_bits(one.prototypes[k].indices, two.prototypes[k].indices)) << c.name << ", flake " << k;
            EXPECT_TRUE(same_bits(one.images[k].pixels, two.images[k].pixels)) << c.name << ", flake " << k;
        }
    }
}
