// Reading EXRs: the three variance layouts give the same variance of the
// mean; missing channels and damaged files are errors naming the file.
#include "stats/exr_image.h"
#include "synthetic.h"

#include <gtest/gtest.h>
#include <cmath>
#include <filesystem>
#include <fstream>

using namespace snowfx::stats;

TEST(ExrIo, RoundTripKeepsChannelsAndAttributes) {
    synthetic::Spec spec;
    spec.layout = synthetic::Layout::kSampleVariance;
    ExrImage img = synthetic::make(spec);
    const std::string path = synthetic::tmp_path("roundtrip.exr");
    write_exr(img, path);
    ExrImage back = read_exr(path);
    ASSERT_EQ(back.width, img.width);
    ASSERT_EQ(back.height, img.height);
    for (size_t c = 0; c < img.channels.size(); ++c) {
        const auto* ch = back.channel(img.channel_names[c]);
        ASSERT_NE(ch, nullptr) << img.channel_names[c];
        EXPECT_EQ(*ch, img.channels[c]) << img.channel_names[c];
    }
    EXPECT_EQ(back.attributes["snowfx:variance"], "sample");
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp" + std::to_string(::getpid())));
}

TEST(ExrIo, VarianceLayoutsAgree) {
    synthetic::Spec spec;
    std::vector<EstimateImage> est;
    for (auto layout : {synthetic::Layout::kVarianceOfMean, synthetic::Layout::kSampleVariance,
                        synthetic::Layout::kSumSq}) {
        spec.layout = layout;
        const std::string path = synthetic::tmp_path("layout.exr");
        write_exr(synthetic::make(spec), path);
        est.push_back(estimates(read_exr(path), {"R", "G", "B"}));
    }
    EXPECT_EQ(est[0].variance_source, "variance");
    EXPECT_EQ(est[1].variance_source, "variance/spp");
    EXPECT_EQ(est[2].variance_source, "sumsq");
    for (int c = 0; c < 3; ++c)
        for (size_t i = 0; i < est[0].channels[c].var_of_mean.size(); ++i) {
            const double v = est[0].channels[c].var_of_mean[i];
            ASSERT_NEAR(est[1].channels[c].var_of_mean[i], v, 1e-6 * v + 1e-12) << i;
            // sum of squares in float loses a few digits to cancellation
            ASSERT_NEAR(est[2].channels[c].var_of_mean[i], v, 1e-3 * v + 1e-9) << i;
        }
}

TEST(ExrIo, BeautyLayerNamesFound) {
    ExrImage img;
    img.width = img.height = 2;
    img.channel_names = {"beauty.R", "variance.R"};
    img.channels = {{1, 2, 3, 4}, {0, 0, 0, 0}};
    EstimateImage e = estimates(img, {"R"});
    EXPECT_EQ(e.channels[0].mean[3], 4);
}

TEST(ExrIo, MissingChannelNamesFileAndChannels) {
    synthetic::Spec spec;
    ExrImage img = synthetic::make(spec);
    img.path = "some/file.exr";
    try {
        estimates(img, {"R", "Z"});
        FAIL();
    } catch (const ImageError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("some/file.exr"), std::string::npos) << m;
        EXPECT_NE(m.find("'Z'"), std::string::npos) << m;
        EXPECT_NE(m.find("variance.R"), std::string::npos) << m;  // lists what exists
    }
}

TEST(ExrIo, MissingAndTruncatedFilesAreErrors) {
    EXPECT_THROW(read_exr(synthetic::tmp_path("does-not-exist.exr")), ImageError);
    synthetic::Spec spec;
    spec.width = spec.height = 128;
    const std::string path = synthetic::tmp_path("truncated.exr");
    write_exr(synthetic::make(spec), path);
    const auto size = std::filesystem::file_size(path);
    std::filesystem::resize_file(path, size / 2);
    EXPECT_THROW(read_exr(path), ImageError);
    std::ofstream(synthetic::tmp_path("garbage.exr")) << "not an image";
    EXPECT_THROW(read_exr(synthetic::tmp_path("garbage.exr")), ImageError);
}
