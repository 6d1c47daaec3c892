// Regions and masks select exactly the pixels they name.
#include "stats/channel_stats.h"
#include "stats/selection.h"

#include <gtest/gtest.h>
#include <cmath>

using namespace snowfx::stats;

namespace {
// R = x + 1000 y (so a pixel's value names it); object_id: 7 in the right
// half, 3 elsewhere; snow mask "mask.Y": 1 in the bottom 4 rows.
ExrImage labelled(int w, int h) {
    ExrImage img;
    img.width = w;
    img.height = h;
    img.channel_names = {"R", "variance.R", "object_id", "mask.Y"};
    img.channels.assign(4, std::vector<float>(size_t(w) * h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            img.channels[0][i] = float(x + 1000 * y);
            img.channels[1][i] = 1.0f;
            img.channels[2][i] = x >= w / 2 ? 7.0f : 3.0f;
            img.channels[3][i] = y >= h - 4 ? 1.0f : 0.0f;
        }
    return img;
}
}  // namespace

TEST(Selection, ParseRegionAndMask) {
    Region r = parse_region("1,2,30,40");
    EXPECT_EQ(r.x0, 1);
    EXPECT_EQ(r.y0, 2);
    EXPECT_EQ(r.x1, 30);
    EXPECT_EQ(r.y1, 40);
    for (const char* bad : {"", "1,2,3", "1,2,3,4,5", "a,b,c,d", "5,0,5,10", "0,5,10,2", "-1,0,4,4"})
        EXPECT_THROW(parse_region(bad), std::invalid_argument) << bad;
    MaskSpec m = parse_mask("object_id=7");
    EXPECT_EQ(m.aov, "object_id");
    ASSERT_TRUE(m.id.has_value());
    EXPECT_EQ(*m.id, 7);
    EXPECT_FALSE(parse_mask("mask").id.has_value());
    for (const char* bad : {"", "=3", "object_id=", "object_id=x", "object_id=1.5"})
        EXPECT_THROW(parse_mask(bad), std::invalid_argument) << bad;
}

TEST(Selection, RegionIsHalfOpenRectangle) {
    ExrImage img = labelled(16, 12);
    auto sel = select_pixels(img, parse_region("2,3,5,7"), std::nullopt);
    auto s = channel_stats(estimates(img, {"R"}), sel);
    EXPECT_EQ(s[0].pixels, 3u * 4u);
    EXPECT_EQ(s[0].min, 2 + 1000 * 3);
    EXPECT_EQ(s[0].max, 4 + 1000 * 6);
    EXPECT_DOUBLE_EQ(s[0].mean, 3 + 1000 * 4.5);
    EXPECT_NEAR(s[0].std_error, std::sqrt(12.0) / 12, 1e-12);
}

TEST(Selection, RegionOutsideImageIsError) {
    ExrImage img = labelled(16, 12);
    EXPECT_THROW(select_pixels(img, parse_region("0,0,17,4"), std::nullopt), ImageError);
    EXPECT_NO_THROW(select_pixels(img, parse_region("0,0,16,12"), std::nullopt));
}

TEST(Selection, ObjectIdMask) {
    ExrImage img = labelled(16, 12);
    auto sel = select_pixels(img, std::nullopt, parse_mask("object_id=7"));
    auto s = channel_stats(estimates(img, {"R"}), sel);
    EXPECT_EQ(s[0].pixels, 8u * 12u);
    EXPECT_EQ(s[0].min, 8);
    EXPECT_EQ(s[0].max, 15 + 1000 * 11);
    auto none = select_pixels(img, std::nullopt, parse_mask("object_id=5"));
    EXPECT_EQ(channel_stats(estimates(img, {"R"}), none)[0].pixels, 0u);
}

TEST(Selection, CoverageMaskByLayerName) {
    ExrImage img = labelled(16, 12);
    auto sel = select_pixels(img, std::nullopt, parse_mask("mask"));  // finds mask.Y
    auto s = channel_stats(estimates(img, {"R"}), sel);
    EXPECT_EQ(s[0].pixels, 16u * 4u);
    EXPECT_EQ(s[0].min, 0 + 1000 * 8);
}

TEST(Selection, RegionAndMaskIntersect) {
    ExrImage img = labelled(16, 12);
    auto sel = select_pixels(img, parse_region("6,0,10,12"), parse_mask("object_id=3"));
    auto s = channel_stats(estimates(img, {"R"}), sel);
    EXPECT_EQ(s[0].pixels, 2u * 12u);  // x = 6, 7
    EXPECT_EQ(s[0].max, 7 + 1000 * 11);
}

TEST(Selection, MissingMaskAovIsError) {
    ExrImage img = labelled(4, 4);
    EXPECT_THROW(select_pixels(img, std::nullopt, parse_mask("snow_mask")), ImageError);
}
