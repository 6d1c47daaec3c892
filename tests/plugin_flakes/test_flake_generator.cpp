// The "flakes" generator through the internal generator interface: prototypes,
// images, stats, parameter errors.
#include "abi/generator.h"
#include "flakes/flakes_generator.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace snowfx::plugin;

namespace {

struct FlakesRun {
    std::vector<snowfx_param_value> values;
    std::vector<std::string> names;
    void set(const std::string& n, double v) {
        names.push_back(n);
        snowfx_param_value pv{};
        pv.struct_size = sizeof pv;
        pv.type = SNOWFX_PARAM_FLOAT;
        pv.number[0] = v;
        values.push_back(pv);
    }
    Output run(uint64_t seed = 1) {
        for (size_t i = 0; i < values.size(); ++i) values[i].name = names[i].c_str();
        snowfx_generate_input in{};
        in.struct_size = sizeof in;
        in.param_count = uint32_t(values.size());
        in.params = values.data();
        in.seed = seed;
        static const Generator g = flakes::make_flakes();
        Params p = Params::from_input(g.params, in);
        Context ctx(in);
        Output out;
        g.run(ctx, p, out);
        return out;
    }
};

}  // namespace

TEST(FlakesGenerator, OutputsPrototypesImagesAndStats) {
    FlakesRun r;
    r.set("radius", 40);
    r.set("flake_count", 3);
    r.set("triangle_budget", 2000);
    r.set("image_size", 64);
    Output out = r.run();
    ASSERT_EQ(out.prototypes.size(), 3u);
    ASSERT_EQ(out.images.size(), 3u);
    for (auto& m : out.prototypes) {
        EXPECT_EQ(m.material, "ice");
        EXPECT_LE(m.indices.size() / 3, 2000u);
        EXPECT_GT(m.indices.size() / 3, 100u);
    }
    EXPECT_EQ(out.images[0].width, 64u);
    EXPECT_EQ(out.images[0].channels, 3u);
    EXPECT_EQ(out.images[0].pixels.size(), 64u * 64u * 3u);
    // The image shows ice (bright) at the centre and background in the corner.
    const auto& px = out.images[0].pixels;
    EXPECT_GT(px[(32 * 64 + 32) * 3], 0.2f);
    EXPECT_LT(px[0], 0.05f);
    bool has_grid = false;
    for (auto& s : out.stats) has_grid |= s.name == "flakes_grid_bytes" && s.value > 0;
    EXPECT_TRUE(has_grid);
    // Deterministic.
    Output again = r.run();
    EXPECT_EQ(again.prototypes[2].positions, out.prototypes[2].positions);
}

TEST(FlakesGenerator, ArrangeEmitsOneInstancePerPrototype) {
    FlakesRun r;
    r.set("radius", 20);
    r.set("flake_count", 3);
    r.set("triangle_budget", 500);
    r.set("image_size", 0);
    Output plain = r.run();
    EXPECT_TRUE(plain.instances.empty());
    EXPECT_TRUE(plain.images.empty());
    r.names.push_back("arrange");
    snowfx_param_value pv{};
    pv.struct_size = sizeof pv;
    pv.type = SNOWFX_PARAM_BOOL;
    pv.number[0] = 1;
    r.values.push_back(pv);
    Output out = r.run();
    ASSERT_EQ(out.instances.size(), 1u);
    const OutInstances& in = out.instances[0];
    ASSERT_EQ(in.prototype_ids, (std::vector<uint32_t>{0, 1, 2}));
    ASSERT_EQ(in.motion_steps, 1u);
    ASSERT_EQ(in.transforms.size(), 3u * 12u);
    // Flakes lie flat (prototype z → world ±Y within the 8° tilt), 1.2 diameters apart.
    for (int i = 0; i < 3; ++i) EXPECT_GT(in.transforms[i * 12 + 7], std::cos(9.0 * snowfx::common::kPi / 180.0));
    EXPECT_NEAR(in.transforms[12 + 9] - in.transforms[9], 1.2 * 0.003, 1e-7);
}

TEST(FlakesGenerator, IsRegistered) {
    flakes::make_flakes();  // links the generator's object file (and its Registrar)
    const Generator* g = find_generator("flakes");
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->flags, 0u);
}

TEST(FlakesGenerator, RejectsUnstableAlphaNamingIt) {
    FlakesRun r;
    r.set("alpha", 2.7);
    r.set("radius", 10);
    try {
        r.run();
        FAIL() << "alpha 2.7 accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_EQ(std::string(e.what()).rfind("alpha", 0), 0u) << e.what();
    }
}
