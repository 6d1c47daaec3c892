// The shared snow-type table (snowfx/common/snow_types.h).
#include "snowfx/common/snow_types.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

using namespace snowfx::common;

TEST(SnowTypes, NamesAreUniqueAndAnglesRiseWithinLooseDrySnow) {
    std::set<std::string> names;
    double previous = 0;
    for (const SnowType& t : kSnowTypes) {
        EXPECT_TRUE(names.insert(t.name).second) << t.name;
        EXPECT_GT(t.repose_deg, previous) << t.name << ": the table runs from the shallowest to the steepest";
        // Loose dry snow stands at roughly 35-55 degrees (docs/cover.md).
        EXPECT_GE(t.repose_deg, 35.0) << t.name;
        EXPECT_LE(t.repose_deg, 55.0) << t.name;
        previous = t.repose_deg;
        EXPECT_EQ(find_snow_type(t.name), &t);
    }
    EXPECT_EQ(find_snow_type("slush"), nullptr);
    EXPECT_EQ(find_snow_type(""), nullptr);
    EXPECT_EQ(find_snow_type("Fine"), nullptr) << "names are matched exactly";
}
