// Cover and grains read one snow-type table (snowfx/common/snow_types.h):
// cover's snow_type angle, the grains' repose presets and the parameter's
// listed values all come from it.
#include "cover/settings.h"
#include "grains/repose.h"
#include "snowfx/common/snow_types.h"

#include <gtest/gtest.h>

#include <string>

using snowfx::common::find_snow_type;
using snowfx::common::kSnowTypes;
using snowfx::common::SnowType;

TEST(ReposeTable, CoverSnowTypesAreTheSharedTable) {
    for (const SnowType& t : kSnowTypes) EXPECT_EQ(snowfx::plugin::cover::repose_preset(t.name), t.repose_deg) << t.name;
    EXPECT_THROW(snowfx::plugin::cover::repose_preset("slush"), snowfx::plugin::InvalidArgument);
    for (const auto& d : snowfx::plugin::cover::cover_params()) {
        if (d.name != "snow_type") continue;
        for (const SnowType& t : kSnowTypes) {
            EXPECT_NE(("|" + d.enum_values + "|").find("|" + std::string(t.name) + "|"), std::string::npos) << t.name;
            EXPECT_NE(d.doc.find(t.name), std::string::npos) << t.name;
        }
    }
}

TEST(ReposeTable, GrainPresetsStandAtTheSharedAngles) {
    ASSERT_FALSE(snowfx::plugin::grains::repose_presets().empty());
    for (const auto& p : snowfx::plugin::grains::repose_presets()) {
        const SnowType* t = find_snow_type(p.name);
        ASSERT_NE(t, nullptr) << p.name << " is not a snow type of the shared table";
        EXPECT_EQ(p.angle_deg, float(t->repose_deg)) << p.name;
    }
}
