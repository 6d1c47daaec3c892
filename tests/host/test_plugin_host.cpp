#include "host/plugin_host.h"
#include "scene/errors.h"

#include <gtest/gtest.h>

#include <cstddef>

using namespace snowfx;
using namespace snowfx::host;

TEST(PluginHost, LoadsTheBuiltPluginAndConvertsItsSchema) {
    auto p = Plugin::load(SNOWFX_PLUGIN_PATH);
    EXPECT_EQ(p->api().abi_major, SNOWFX_ABI_VERSION_MAJOR);
    const GeneratorInfo* cover = p->find("cover");
    ASSERT_NE(cover, nullptr) << "the bundled plugin must carry the cover generator";
    EXPECT_FALSE(cover->animated());
    const ParamSpec* depth = nullptr;
    for (auto& s : cover->params)
        if (s.name == "depth") depth = &s;
    ASSERT_NE(depth, nullptr);
    EXPECT_EQ(depth->type, ParamType::Float);
    EXPECT_GE(depth->min_value, 0.0);  // a depth cannot be negative
    EXPECT_EQ(depth->unit, "m");
    // The converted table is the published one, in order, entry for entry.
    const snowfx_generator_desc* d = nullptr;
    for (uint32_t i = 0; i < p->api().generator_count; ++i)
        if (std::string(p->api().generator(i)->id) == "cover") d = p->api().generator(i);
    ASSERT_NE(d, nullptr);
    ASSERT_EQ(cover->params.size(), d->param_count);
    for (uint32_t k = 0; k < d->param_count; ++k) {
        EXPECT_EQ(cover->params[k].name, d->params[k].name);
        EXPECT_EQ(cover->params[k].default_number[0], d->params[k].default_number[0]);
    }
}

TEST(PluginHost, RefusesADifferentMajorVersion) {
    try {
        Plugin::load(SNOWFX_PLUGIN_PATH, SNOWFX_ABI_VERSION_MAJOR + 1, 0);
        FAIL() << "a host with another ABI major version was accepted";
    } catch (const PluginError& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find("plugin refused ABI " + std::to_string(SNOWFX_ABI_VERSION_MAJOR + 1) + ".0"), std::string::npos) << msg;
    }
}

TEST(PluginHost, MissingLibraryAndMissingGeneratorAreClearErrors) {
    try {
        Plugin::load("/nonexistent/snowfx_x.so");
        FAIL();
    } catch (const PluginError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("cannot load plugin /nonexistent/snowfx_x.so: ", 0), 0u) << e.what();
    }
    PluginRegistry reg;
    try {
        reg.generator_params("snow", "blizzard");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("plugin \"snow\" has no generator \"blizzard\" (it has: ", 0), 0u)
            << e.what();
    }
    // A path is a name only with the opt-in (scenes name plugins; docs/security.md).
    try {
        reg.generator_params(SNOWFX_PLUGIN_PATH, "cover");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("expected a plugin name"), std::string::npos) << e.what();
    }
    PluginRegistry allowed(true);
    EXPECT_FALSE(allowed.generator_params(SNOWFX_PLUGIN_PATH, "cover").empty());
}

TEST(PluginHost, LibraryPathOfAName) {
    EXPECT_EQ(plugin_library_path("/x/y.so"), "/x/y.so");
    EXPECT_EQ(plugin_library_path("lib/y.so"), "lib/y.so");
    std::string snow = plugin_library_path("snow");
    EXPECT_EQ(snow.substr(snow.size() - 15), "/snowfx_snow.so");
}

TEST(PluginHost, ConvertParamChecksSizeAndSplitsEnums) {
    snowfx_param_desc d{};
    d.struct_size = sizeof d;
    d.name = "snow_type";
    d.type = SNOWFX_PARAM_ENUM;
    d.default_string = "fine";
    d.enum_values = "fluffy|fine|granular";
    d.min_value = 0, d.max_value = 0;
    ParamSpec s = convert_param(d);
    EXPECT_EQ(s.type, ParamType::Enum);
    EXPECT_EQ(s.enum_values, (std::vector<std::string>{"fluffy", "fine", "granular"}));
    EXPECT_EQ(s.default_string, "fine");
    d.struct_size = offsetof(snowfx_param_desc, unit);  // an older, smaller layout without unit/doc
    EXPECT_THROW(convert_param(d), PluginError);
}
