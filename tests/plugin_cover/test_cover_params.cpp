// Bad cover parameters give clear errors naming the parameter.
#include "cover/settings.h"

#include <gtest/gtest.h>

using namespace snowfx::plugin;

namespace {
snowfx_param_value num(const char* n, snowfx_param_type t, double a, double b = 0, double c = 0) {
    snowfx_param_value v{};
    v.struct_size = sizeof v;
    v.name = n, v.type = t, v.number[0] = a, v.number[1] = b, v.number[2] = c;
    return v;
}
std::string error_of(std::vector<snowfx_param_value> values) {
    snowfx_generate_input in{};
    in.struct_size = sizeof in;
    in.param_count = uint32_t(values.size());
    in.params = values.data();
    try {
        cover::cover_settings(Params::from_input(cover::cover_params(), in), 0);
    } catch (const InvalidArgument& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(CoverParams, DefaultsAreValid) {
    EXPECT_EQ(error_of({}), "");
    auto s = []() {
        snowfx_generate_input in{};
        in.struct_size = sizeof in;
        return cover::cover_settings(Params::from_input(cover::cover_params(), in), 0);
    }();
    EXPECT_DOUBLE_EQ(s.repose_deg, 50.0);
    EXPECT_DOUBLE_EQ(s.fall_direction.y, -1.0);
}

TEST(CoverParams, BadValuesNameTheParameter) {
    EXPECT_EQ(error_of({num("depth", SNOWFX_PARAM_FLOAT, -0.1)}), "depth: expected a value in [0, 1000], got -0.1");
    EXPECT_EQ(error_of({num("spread", SNOWFX_PARAM_FLOAT, 91)}), "spread: expected a value in [0, 90], got 91");
    EXPECT_EQ(error_of({num("fall_direction", SNOWFX_PARAM_VEC3, 0, 0, 0)}),
              "fall_direction: expected a non-zero vector, got (0.000000, 0.000000, 0.000000)");
    EXPECT_EQ(error_of({num("fall_direction", SNOWFX_PARAM_VEC3, 0, std::nan(""), 0)}),
              "fall_direction: expected a finite number, got nan");
    EXPECT_EQ(error_of({num("wind_bias", SNOWFX_PARAM_FLOAT, 0.5), num("wind_direction", SNOWFX_PARAM_VEC3, 0, 1, 0)}),
              "wind_direction: expected a vector with a non-zero horizontal part, got (0.000000, 1.000000, 0.000000)");
    EXPECT_EQ(error_of({num("density", SNOWFX_PARAM_FLOAT, 0)}), "density: expected a value in [1, 917], got 0");
}

TEST(CoverParams, PresetsAndOverride) {
    EXPECT_DOUBLE_EQ(cover::repose_preset("fluffy"), 50.0);
    EXPECT_DOUBLE_EQ(cover::repose_preset("fine"), 48.5);
    EXPECT_DOUBLE_EQ(cover::repose_preset("granular"), 42.0);
    EXPECT_DOUBLE_EQ(cover::repose_preset("coarse"), 39.0);
    snowfx_param_value v[2] = {num("repose_angle", SNOWFX_PARAM_FLOAT, 33), {}};
    v[1].struct_size = sizeof v[1];
    v[1].name = "snow_type", v[1].type = SNOWFX_PARAM_ENUM, v[1].string = "coarse";
    snowfx_generate_input in{};
    in.struct_size = sizeof in;
    in.param_count = 2, in.params = v;
    EXPECT_DOUBLE_EQ(cover::cover_settings(Params::from_input(cover::cover_params(), in), 0).repose_deg, 33.0);
}
