// The shared constants (snowfx/common/constants.h).
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

using namespace snowfx::common;

// The float constants equal what the renderer computed in float before they
// were shared (so no image moved): 1 / (2π) in float arithmetic.
static_assert(1 / (2 * kPiF) == kInv2PiF);
static_assert(2 * kPiF == kTwoPiF);

TEST(Constants, FloatsAreTheNearestFloatsOfTheDoubles) {
    const std::pair<double, float> c[] = {{kPi, kPiF},         {kTwoPi, kTwoPiF},   {kHalfPi, kHalfPiF},
                                          {kInvPi, kInvPiF},   {kInv2Pi, kInv2PiF}, {kInv4Pi, kInv4PiF},
                                          {kDegToRad, kDegToRadF}};
    for (const auto& [d, f] : c) EXPECT_EQ(float(d), f) << d;
}

TEST(Constants, AgreeWithTheLibrary) {
    EXPECT_DOUBLE_EQ(kPi, std::acos(-1.0));
    EXPECT_DOUBLE_EQ(kHalfPi, std::atan(1.0) * 2);
    EXPECT_DOUBLE_EQ(kDegToRad * 180, kPi);
    EXPECT_DOUBLE_EQ(kDegToRad * kRadToDeg, 1.0);
    EXPECT_DOUBLE_EQ(kInvPi * kPi, 1.0);
    EXPECT_DOUBLE_EQ(kInv4Pi * 4 * kPi, 1.0);
}
