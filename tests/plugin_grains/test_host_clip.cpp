// Clipping host meshes to the snow's surroundings (grains/host_clip.h).
#include "grains/host_clip.h"
#include "grains/host_collision.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace snowfx::plugin::grains;

namespace {

double area(const std::vector<glm::vec3>& pos, const std::vector<uint32_t>& idx) {
    double a = 0;
    for (size_t i = 0; i + 2 < idx.size(); i += 3)
        a += 0.5 * glm::length(glm::cross(pos[idx[i + 1]] - pos[idx[i]], pos[idx[i + 2]] - pos[idx[i]]));
    return a;
}

}  // namespace

// A 14 m ground quad clipped to a 1 m x 0.5 m column keeps exactly that
// rectangle (area 0.5 m², every vertex inside, at y = 0).
TEST(HostClip, GroundPlaneIsCutToTheColumns) {
    const std::vector<glm::vec3> pos{{-7, 0, -7}, {7, 0, -7}, {7, 0, 7}, {-7, 0, 7}};
    const std::vector<uint32_t> idx{0, 2, 1, 0, 3, 2};
    std::vector<glm::vec3> out;
    std::vector<uint32_t> out_idx;
    clip_to_columns(pos, idx, {-0.5f, 1.0f}, {0.5f, 1.5f}, out, out_idx);
    EXPECT_NEAR(area(out, out_idx), 0.5, 1e-5);
    for (auto& p : out) {
        EXPECT_GE(p.x, -0.5f);
        EXPECT_LE(p.x, 0.5f);
        EXPECT_GE(p.z, 1.0f);
        EXPECT_LE(p.z, 1.5f);
        EXPECT_EQ(p.y, 0.0f);
    }
    // Winding kept: the clipped triangles' normals still point the way the
    // quad's do.
    for (size_t i = 0; i + 2 < out_idx.size(); i += 3)
        EXPECT_GT(glm::cross(out[out_idx[i + 1]] - out[out_idx[i]], out[out_idx[i + 2]] - out[out_idx[i]]).y, 0.0f);
}

// Inside: copied unchanged; outside: dropped; a vertical triangle crossing
// one side: cut, heights kept (y is not clipped).
TEST(HostClip, InsideKeptOutsideDroppedCrossingCut) {
    const std::vector<glm::vec3> pos{{0.1f, 0, 0.1f}, {0.2f, 0, 0.1f}, {0.1f, 1, 0.1f},   // inside
                                     {5, 0, 5},       {6, 0, 5},       {5, 1, 5},         // outside
                                     {0, 0, 0.5f},    {2, 0, 0.5f},    {0, 2, 0.5f}};     // crosses x = 1
    const std::vector<uint32_t> idx{0, 1, 2, 3, 4, 5, 6, 7, 8};
    std::vector<glm::vec3> out;
    std::vector<uint32_t> out_idx;
    clip_to_columns(pos, idx, {-1, -1}, {1, 1}, out, out_idx);
    ASSERT_GE(out_idx.size(), 6u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(out[out_idx[k]], pos[k]);
    // The crossing triangle's part with x <= 1: area 2 - 0.5 (the cut-off corner).
    std::vector<uint32_t> rest(out_idx.begin() + 3, out_idx.end());
    EXPECT_NEAR(area(out, rest), 2.0 - 0.5, 1e-5);
    float top = 0;
    for (auto& p : out) {
        top = std::max(top, p.y);
        EXPECT_LE(p.x, 1.0f);
    }
    EXPECT_FLOAT_EQ(top, 2.0f);
}
