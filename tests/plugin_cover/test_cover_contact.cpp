// Where the ground's snow meets a statue's base (issue 25, docs/cover.md
// "Snow against the host"): snow falling from straight above reaches the foot
// of a wall, so the ground's cover meets the host, with no bare slit between.
#include "cover/cover_mesh.h"
#include "cover_scenes.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::CoverSettings;
using plugin::cover::compute_coverage;

namespace {

// A closed vertical cylinder (n sides) of radius r from y = y0 to y1 around (cx, cz).
InputMesh cylinder(double r, double y0, double y1, int n, double cx, double cz) {
    InputMesh m;
    for (int k = 0; k < n; ++k) {
        const double a = 2 * snowfx::common::kPi * k / n;
        m.positions.push_back({float(cx + r * std::cos(a)), float(y0), float(cz + r * std::sin(a))});
        m.positions.push_back({float(cx + r * std::cos(a)), float(y1), float(cz + r * std::sin(a))});
    }
    const uint32_t bot = uint32_t(m.positions.size()), top = bot + 1;
    m.positions.push_back({float(cx), float(y0), float(cz)});
    m.positions.push_back({float(cx), float(y1), float(cz)});
    for (int k = 0; k < n; ++k) {
        const uint32_t a0 = 2 * k, a1 = a0 + 1, b0 = 2 * ((k + 1) % n), b1 = b0 + 1;
        m.indices.insert(m.indices.end(), {a0, a1, b0, b0, a1, b1, bot, a0, b0, top, b1, a1});
    }
    return finish(std::move(m), "column", 2);
}

}  // namespace

// A column standing on (sunk 5 cm into) the ground, default fall (5-degree
// cone), 10 cm of snow at a 12 mm spacing: on rings 1 mm to 5 cm from the
// column's wall, the ground's cover mesh covers (all but 5 % of) the ring, and its top
// stands at least 40 % of the open ground's depth high (next to a wall half
// the cone is open: about half the depth, less the cone's rim). The mesh kept
// only triangles whose three vertices carry snow, and the ground's vertices
// under the foot carry none: it ended up to a spacing short of the wall, a
// dark slit at every statue's foot. At the origin and 1 km from it.
TEST(CoverContact, GroundSnowMeetsAColumnsFoot) {
    for (glm::dvec3 o : {glm::dvec3(0.031, 0, -0.017), glm::dvec3(812.3, 35, -640.7)}) {
        SCOPED_TRACE("column at x=" + std::to_string(o.x));
        CoverSettings s;
        s.sample_spacing = 0.012;
        const double R = 0.15;
        InputMesh ground = plane(1.6, 8, 0, "ground", 1);
        for (auto& p : ground.positions) p += glm::vec3(o);
        ground = finish(std::move(ground), "ground", 1);
        const auto cov = compute_coverage({ground, cylinder(R, o.y - 0.05, o.y + 1.0, 64, o.x, o.z)}, s, nullptr);
        const auto& g = cov.surfaces.at(0);
        ASSERT_EQ(g.name, "ground");
        const plugin::OutMesh m = plugin::cover::closed_cover_mesh(g, 1e-2 * s.depth, {}, true);  // as cover_generator.cpp
        const uint32_t n = uint32_t(m.positions.size() / 2);  // [0, n) top vertices
        std::vector<uint32_t> top;
        for (size_t f = 0; f + 2 < m.indices.size(); f += 3) {
            const uint32_t* t = &m.indices[f];
            if (t[0] >= n || t[1] >= n || t[2] >= n) continue;
            const glm::dvec3 c = (glm::dvec3(m.positions[t[0]]) + glm::dvec3(m.positions[t[1]]) + glm::dvec3(m.positions[t[2]])) / 3.0;
            if (std::hypot(c.x - o.x, c.z - o.z) < R + 0.08) top.insert(top.end(), t, t + 3);
        }
        // Height of the top over (x, z), or -1 where no top triangle is above it.
        auto top_height = [&](double x, double z) {
            for (size_t k = 0; k < top.size(); k += 3) {
                const glm::dvec3 a = m.positions[top[k]], b = m.positions[top[k + 1]], c = m.positions[top[k + 2]];
                const double d = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
                if (d == 0) continue;
                const double u = ((x - a.x) * (c.z - a.z) - (c.x - a.x) * (z - a.z)) / d;
                const double v = ((b.x - a.x) * (z - a.z) - (x - a.x) * (b.z - a.z)) / d;
                if (u >= -1e-9 && v >= -1e-9 && u + v <= 1 + 1e-9) return a.y + u * (b.y - a.y) + v * (c.y - a.y) - o.y;
            }
            return -1.0;
        };
        for (double d : {0.001, 0.003, 0.006, 0.01, 0.02, 0.05}) {
            int bare = 0, low = 0;
            const int N = 360;
            for (int k = 0; k < N; ++k) {
                const double a = 2 * snowfx::common::kPi * (k + 0.5) / N;
                // The polygon's flat sides are inside the circle by at most R (1 - cos(pi / 64)).
                const double h = top_height(o.x + (R + d) * std::cos(a), o.z + (R + d) * std::sin(a));
                bare += h < 0, low += h >= 0 && h < 0.4 * s.depth;
            }
            std::printf("  d = %4.0f mm: %d of %d bare, %d lower than 0.4 depth\n", d * 1000, bare, N, low);
            // The slit was a ring: 280 of 360 points bare at 1 mm, 145 at 3 mm.
            // A few single triangles stay open at the wall (1 to 2 %; why is
            // not yet known): at most 5 % of the ring.
            EXPECT_LE(bare, N / 20) << "points " << d * 1000 << " mm from the wall without snow";
            EXPECT_EQ(low, 0) << "points " << d * 1000 << " mm from the wall under 0.4 depth";
        }
    }
}
