// Sphere points as PLY (snowfx generate --points): one vertex element,
// x y z radius, no face element; written and read back bit for bit.
#include "scene/mesh_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace snowfx;

TEST(PointsPly, VertexOnlyFileRoundTripsBitForBit) {
    TriangleMesh p;
    VertexAttribute radius{"radius", 1, {}};
    // Awkward values: far from the origin, tiny, negative, denormal-free.
    for (int i = 0; i < 257; ++i) {
        const float t = float(i);
        p.positions.emplace_back(1e4f + 0.001f * t, -3.25f * std::sin(t), 1e-6f * t);
        radius.data.push_back(0.0025f + 1e-7f * t);
    }
    p.attributes.push_back(radius);
    const std::string bytes = format_ply_binary(p);
    const std::string header = bytes.substr(0, bytes.find("end_header"));
    EXPECT_NE(header.find("element vertex 257\nproperty float x\nproperty float y\nproperty float z\n"
                          "property float radius\n"),
              std::string::npos)
        << header;
    EXPECT_EQ(header.find("element face"), std::string::npos) << header;
    // 12 bytes of position and 4 of radius per point after the header.
    EXPECT_EQ(bytes.size() - (bytes.find("end_header\n") + 11), size_t(257 * 16));

    const TriangleMesh q = parse_ply(bytes, "points.ply");
    ASSERT_EQ(q.positions.size(), p.positions.size());
    EXPECT_EQ(q.triangle_count(), 0u);
    EXPECT_EQ(std::memcmp(q.positions.data(), p.positions.data(), p.positions.size() * sizeof(glm::vec3)), 0);
    const VertexAttribute* r = q.attribute("radius");
    ASSERT_NE(r, nullptr);
    ASSERT_EQ(r->data.size(), radius.data.size());
    EXPECT_EQ(std::memcmp(r->data.data(), radius.data.data(), radius.data.size() * sizeof(float)), 0);
}
