// The walks' occupancy grids (render/geometry/occupancy_grid.h) skip only
// queries whose answer is known: a snow layer on an opaque host renders the
// same image, bit for bit, with and without them — thin layers (walks meet
// the host often), thick ones (the grids skip most queries), and a layer
// whose lower boundary cuts into the host; facing every axis direction, and
// turned obliquely 1e4 m from the origin.
#include "render/render_fixture.h"
#include "scene_helpers.h"
#include "axis_placements.h"

#include "render/geometry/occupancy_grid.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <string>
#include <utility>
#include <vector>

using namespace snowfx;
using namespace snowfx::test;

namespace {

// A 4 x 4 m host box (top at y = 0 before `place`), fresh snow from
// y = bottom to bottom + thickness on it, seen obliquely under sun and sky.
TestScene layer_scene(double thickness, double bottom, const glm::mat4& place) {
    TestScene t(16, 16);
    place_camera(t, place, {0.4f, 1.2f, 0.3f}, {0, 0, 0}, {0, 0, -1}, 30);
    t.material("host", "diffuse").set("color", constant_texture(glm::dvec3(0.2, 0.18, 0.15)));
    t.material("snow", "snow");  // fresh snow, the defaults
    t.light("sky");
    t.mesh(box({4, 1, 4}), "host", place * glm::translate(glm::mat4(1), glm::vec3(0, -0.5f, 0)), 1);
    t.mesh(box({4, thickness, 4}), "snow",
           place * glm::translate(glm::mat4(1), glm::vec3(0, float(bottom + thickness / 2), 0)), 2);
    return t;
}

std::vector<std::pair<std::string, glm::mat4>> placements() { return axis_placements(glm::vec3(7000, -5000, 6000), "oblique, 1e4 m away"); }

struct Case { const char* name; double thickness, bottom; };

}  // namespace

TEST(WalkGrids, SkipOnlyQueriesWhoseAnswerIsKnown) {
    const Case cases[] = {{"3 mm layer", 0.003, 0.0}, {"4 cm layer", 0.04, 0.0}, {"2 cm layer cutting 0.3 mm into the host", 0.02, -0.0003}};
    for (const Case& c : cases)
        for (const auto& [where, place] : placements()) {
            SCOPED_TRACE(std::string(c.name) + ", facing " + where);
            const TestScene t = layer_scene(c.thickness, c.bottom, place);
            render::set_walk_grids_enabled(false);
            render::reset_walk_grid_counts();
            const render::Film without = t.render(16, 5);
            const render::GridCounts asked = render::walk_grid_counts();
            render::set_walk_grids_enabled(true);
            render::reset_walk_grid_counts();
            const render::Film with = t.render(16, 5);
            const render::GridCounts skipped = render::walk_grid_counts();
            // The same walks: the same queries asked of the walk, the same image.
            ASSERT_GT(asked.own_asked, 0u) << "no walk ran";
            EXPECT_EQ(asked.own_skipped + asked.host_skipped, 0u);
            EXPECT_EQ(skipped.own_asked, asked.own_asked);
            EXPECT_EQ(skipped.host_asked, asked.host_asked);
            EXPECT_TRUE(layer(with, "beauty") == layer(without, "beauty")) << "images differ";
            // Not vacuous: near the origin the grids skip queries (far away
            // their float margin, 16 float steps of 1e4 m, covers these layers).
            if (std::string(where).find("1e4") == std::string::npos) {
                EXPECT_GT(skipped.host_skipped, skipped.host_asked / 4) << "host queries skipped";
                if (c.thickness > 0.01) {
                    EXPECT_GT(skipped.own_skipped, 0u) << "boundary queries skipped";
                }
            }
        }
    render::set_walk_grids_enabled(true);
}
