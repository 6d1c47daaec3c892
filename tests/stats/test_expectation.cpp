// Assertions written in tests: parsing and checking against measured stats.
#include "stats/expectation.h"

#include <gtest/gtest.h>
#include <cmath>

using namespace snowfx::stats;

namespace {
std::vector<ChannelStats> one(double mean, double se) {
    ChannelStats s;
    s.name = "R";
    s.pixels = 100;
    s.mean = mean;
    s.std_error = se;
    s.min = 0.1;
    s.max = 0.9;
    s.nan_count = 2;
    return {s};
}
}  // namespace

TEST(Expectation, ParsesTheForms) {
    Expectation e = parse_expectation("mean(R)=0.80±4se");
    EXPECT_EQ(e.stat, "mean");
    EXPECT_EQ(e.channel, "R");
    EXPECT_DOUBLE_EQ(e.value, 0.8);
    EXPECT_DOUBLE_EQ(e.tolerance, 4);
    EXPECT_EQ(e.kind, Expectation::Tol::kStdErrors);
    EXPECT_EQ(parse_expectation("mean(G)=0.5+-0.01").kind, Expectation::Tol::kAbsolute);
    EXPECT_EQ(parse_expectation("max(B)=1±2%").kind, Expectation::Tol::kRelative);
    EXPECT_EQ(parse_expectation("nan(R)=0").kind, Expectation::Tol::kExact);
    for (const char* bad : {"mean(R)", "mean R=1", "avg(R)=1", "mean()=1", "mean(R)=x", "mean(R)=1±", "max(R)=1±2se",
                            "mean(R)=1±-1"})
        EXPECT_THROW(parse_expectation(bad), std::invalid_argument) << bad;
}

TEST(Expectation, StandardErrorTolerance) {
    EXPECT_TRUE(check_expectation(parse_expectation("mean(R)=0.80±4se"), one(0.803, 0.001)).pass);
    auto r = check_expectation(parse_expectation("mean(R)=0.80±4se"), one(0.805, 0.001));
    EXPECT_FALSE(r.pass);
    EXPECT_NEAR(r.allowed, 0.004, 1e-12);
    EXPECT_NE(r.message.find("FAIL"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("0.805"), std::string::npos) << r.message;
}

TEST(Expectation, NoStandardErrorNeverPasses) {
    EXPECT_FALSE(check_expectation(parse_expectation("mean(R)=0.8±4se"), one(0.8, NAN)).pass);
}

TEST(Expectation, OtherStatistics) {
    EXPECT_TRUE(check_expectation(parse_expectation("max(R)=0.9±1%"), one(0.5, 0.01)).pass);
    EXPECT_FALSE(check_expectation(parse_expectation("min(R)=0.2+-0.05"), one(0.5, 0.01)).pass);
    EXPECT_FALSE(check_expectation(parse_expectation("nan(R)=0"), one(0.5, 0.01)).pass);
    EXPECT_TRUE(check_expectation(parse_expectation("nan(R)=2"), one(0.5, 0.01)).pass);
    EXPECT_TRUE(check_expectation(parse_expectation("pixels(R)=100"), one(0.5, 0.01)).pass);
    EXPECT_THROW(check_expectation(parse_expectation("mean(G)=1"), one(0.5, 0.01)), std::invalid_argument);
}
