// Frame specs (OpenCue's documented examples), clamping to the scene's range
// and '#' output patterns.
#include "frames/frames.h"

#include <gtest/gtest.h>

using snowfx::clamp_frames;
using snowfx::expand_output_pattern;
using snowfx::FrameSpecError;
using snowfx::parse_frame_spec;
using V = std::vector<int>;

TEST(FrameSpec, SingleFrame) {
    EXPECT_EQ(parse_frame_spec("1"), V({1}));
    EXPECT_EQ(parse_frame_spec("42"), V({42}));
    EXPECT_EQ(parse_frame_spec("0"), V({0}));
}

TEST(FrameSpec, OpenCueRange) {  // "1-10": frames 1 through 10
    EXPECT_EQ(parse_frame_spec("1-10"), V({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
}

TEST(FrameSpec, OpenCueStep) {  // "1-10x3": 1, 4, 7, 10
    EXPECT_EQ(parse_frame_spec("1-10x3"), V({1, 4, 7, 10}));
    EXPECT_EQ(parse_frame_spec("1-10x2"), V({1, 3, 5, 7, 9}));  // the end is kept only if on the step
}

TEST(FrameSpec, OpenCueList) {  // "1,2,3"
    EXPECT_EQ(parse_frame_spec("1,2,3"), V({1, 2, 3}));
    EXPECT_EQ(parse_frame_spec("5,1,3"), V({5, 1, 3}));  // order given is kept
}

TEST(FrameSpec, OpenCueMixedList) {  // "1-10x2,20-30"
    V expected = {1, 3, 5, 7, 9};
    for (int f = 20; f <= 30; ++f) expected.push_back(f);
    EXPECT_EQ(parse_frame_spec("1-10x2,20-30"), expected);
}

TEST(FrameSpec, DescendingRange) {  // OpenCue: "10-1" counts down
    EXPECT_EQ(parse_frame_spec("10-1"), V({10, 9, 8, 7, 6, 5, 4, 3, 2, 1}));
    EXPECT_EQ(parse_frame_spec("10-1x3"), V({10, 7, 4, 1}));
}

TEST(FrameSpec, NegativeFrames) {
    EXPECT_EQ(parse_frame_spec("-3"), V({-3}));
    EXPECT_EQ(parse_frame_spec("-5--1"), V({-5, -4, -3, -2, -1}));
    EXPECT_EQ(parse_frame_spec("-2-2"), V({-2, -1, 0, 1, 2}));
    EXPECT_EQ(parse_frame_spec("-10--4x3"), V({-10, -7, -4}));
}

TEST(FrameSpec, DuplicatesRemovedFirstKept) {
    EXPECT_EQ(parse_frame_spec("1-3,2,3-5"), V({1, 2, 3, 4, 5}));
}

TEST(FrameSpec, WhitespaceAroundItems) {
    EXPECT_EQ(parse_frame_spec(" 1-3 , 7 "), V({1, 2, 3, 7}));
}

TEST(FrameSpec, ColonRejectedWithExplanation) {
    try {
        parse_frame_spec("1-10:2");
        FAIL() << "':' accepted";
    } catch (const FrameSpecError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("OpenCue"), std::string::npos) << msg;
        EXPECT_NE(msg.find("interleave"), std::string::npos) << msg;
        EXPECT_NE(msg.find("Deadline"), std::string::npos) << msg;
        EXPECT_NE(msg.find("step"), std::string::npos) << msg;
        EXPECT_NE(msg.find("1-10x2"), std::string::npos) << msg;  // the way to write it
    }
}

TEST(FrameSpec, MalformedSpecsRejected) {
    for (const char* bad : {"", " ", "a", "1-", "-", "1-10x", "1-10x0", "1-10x-2", "1,,2", "1,", ",1",
                            "1-10y3", "1.5", "1-2-3", "1x2", "99999999999", "1-10x3x2"}) {
        EXPECT_THROW(parse_frame_spec(bad), FrameSpecError) << '"' << bad << '"';
    }
}

TEST(FrameSpec, ErrorNamesTheSpec) {
    try {
        parse_frame_spec("1-5,abc");
        FAIL();
    } catch (const FrameSpecError& e) {
        EXPECT_NE(std::string(e.what()).find("1-5,abc"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("abc"), std::string::npos);
    }
}

TEST(FrameSpec, HugeRangeRejected) {
    EXPECT_THROW(parse_frame_spec("1-2000000000"), FrameSpecError);
}

TEST(ClampFrames, KeepsInsideRangeInOrder) {
    EXPECT_EQ(clamp_frames({1, 2, 3, 4, 5}, 2, 4), V({2, 3, 4}));
    EXPECT_EQ(clamp_frames({9, 1, 5}, 1, 5), V({1, 5}));
    // A chunk past the end (OpenCue's off-by-chunk) renders only valid frames.
    EXPECT_EQ(clamp_frames(parse_frame_spec("111-130"), 1, 120), V({111, 112, 113, 114, 115, 116, 117, 118, 119, 120}));
    EXPECT_TRUE(clamp_frames(parse_frame_spec("121-130"), 1, 120).empty());
    EXPECT_EQ(clamp_frames({-3, -1, 0}, -2, 0), V({-1, 0}));
}

TEST(OutputPattern, HashRunIsZeroPadded) {
    EXPECT_EQ(expand_output_pattern("out/beauty.####.exr", 12, true), "out/beauty.0012.exr");
    EXPECT_EQ(expand_output_pattern("f#.exr", 7, true), "f7.exr");
    EXPECT_EQ(expand_output_pattern("f###.exr", 12345, true), "f12345.exr");  // wider than the run: not cut
    EXPECT_EQ(expand_output_pattern("f####.exr", 0, false), "f0000.exr");
}

TEST(OutputPattern, LastRunOnly) {
    EXPECT_EQ(expand_output_pattern("shot##/frame.###.exr", 5, true), "shot##/frame.005.exr");
}

TEST(OutputPattern, NegativeFramesKeepSign) {
    EXPECT_EQ(expand_output_pattern("f.####.exr", -12, true), "f.-0012.exr");
}

TEST(OutputPattern, NoHashes) {
    EXPECT_EQ(expand_output_pattern("out/image.exr", 3, false), "out/image.exr");
    EXPECT_EQ(expand_output_pattern("out/image.exr", 3, true), "out/image_0003.exr");
    EXPECT_EQ(expand_output_pattern("out.d/image", 3, true), "out.d/image_0003");  // dot in a folder
    EXPECT_EQ(expand_output_pattern("image", 42, true), "image_0042");
    EXPECT_EQ(expand_output_pattern(".hidden", 1, true), ".hidden_0001");
}

TEST(FormatFrameSpec, CompactRuns) {
    using snowfx::format_frame_spec;
    EXPECT_EQ(format_frame_spec({1, 2, 3, 4}), "1-4");
    EXPECT_EQ(format_frame_spec({1, 4, 7, 10}), "1-10x3");
    EXPECT_EQ(format_frame_spec({1, 5}), "1,5");
    EXPECT_EQ(format_frame_spec({1, 2}), "1-2");
    EXPECT_EQ(format_frame_spec({7}), "7");
    EXPECT_EQ(format_frame_spec({}), "");
    EXPECT_EQ(format_frame_spec({-3, -2, -1}), "-3--1");
    EXPECT_EQ(format_frame_spec({5, 4, 3}), "5,4,3");  // descending stays a list
}

TEST(FormatFrameSpec, RoundTripsThroughTheParser) {
    for (const char* spec : {"1-10x2,20-30", "1,2,3", "1-120", "3,9,27,81", "-5--1,0,10-20x5,100", "10-1"}) {
        const auto frames = parse_frame_spec(spec);
        EXPECT_EQ(parse_frame_spec(snowfx::format_frame_spec(frames)), frames) << spec;
    }
}
