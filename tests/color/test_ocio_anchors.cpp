// Anchors of our config.ocio (values from OCIO 2.1 built-in transforms, see
// docs/render-tests.md): scene-linear grey through each view.
#include "color/ocio.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace snowfx;

static float through_view(float v, const char* view) {
    float rgb[3] = {v, v, v};
    color::apply_view(rgb, 1, view);
    EXPECT_NEAR(rgb[0], rgb[1], 1e-6);
    EXPECT_NEAR(rgb[1], rgb[2], 1e-6);
    return rgb[0];
}

TEST(OcioAnchors, StandardViewIsUnclampedSrgb) {
    EXPECT_NEAR(through_view(0.18f, "Standard"), 0.461356f, 2e-5);
    EXPECT_NEAR(through_view(1.0f, "Standard"), 1.0f, 2e-5);
    EXPECT_NEAR(through_view(4.0f, "Standard"), 1.824796f, 5e-5);  // not clamped
    EXPECT_NEAR(through_view(0.0f, "Standard"), 0.0f, 1e-6);
}

TEST(OcioAnchors, AcesSdrView) {
    EXPECT_NEAR(through_view(0.18f, "ACES 1.0 SDR"), 0.355954f, 2e-4);
    EXPECT_NEAR(through_view(1.0f, "ACES 1.0 SDR"), 0.811971f, 2e-4);
    EXPECT_NEAR(through_view(4.0f, "ACES 1.0 SDR"), 0.955280f, 2e-4);
}

TEST(OcioAnchors, EightBitGrey) {
    // 0.18 grey in an 8-bit PNG is 118/255.
    float v = through_view(0.18f, "Standard");
    EXPECT_EQ(int(v * 255.0f + 0.5f), 118);
}

TEST(OcioAnchors, ViewsListed) {
    auto v = color::views();
    ASSERT_EQ(v.size(), 2u);
    EXPECT_EQ(v[0], "Standard");
    EXPECT_EQ(v[1], "ACES 1.0 SDR");
}

TEST(OcioColorSpaces, SrgbTextureDecodesToLinear) {
    float rgb[3] = {0.461356f, 1.0f, 0.0f};
    color::to_scene_linear(rgb, 1, "sRGB");
    EXPECT_NEAR(rgb[0], 0.18f, 1e-4);
    EXPECT_NEAR(rgb[1], 1.0f, 1e-4);
    EXPECT_NEAR(rgb[2], 0.0f, 1e-5);
    float lin[3] = {0.3f, 0.5f, 2.0f};
    color::to_scene_linear(lin, 1, "Linear Rec.709");
    EXPECT_NEAR(lin[0], 0.3f, 1e-5);
    EXPECT_NEAR(lin[2], 2.0f, 1e-5);
}

TEST(OcioErrors, UnknownViewAndColorSpaceAreClearErrors) {
    float rgb[3] = {0.5f, 0.5f, 0.5f};
    try {
        color::apply_view(rgb, 1, "Filmic");
        FAIL() << "expected an error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("Filmic"), std::string::npos) << e.what();
    }
    EXPECT_THROW(color::to_scene_linear(rgb, 1, "NoSuchSpace"), std::runtime_error);
}
