// Tiles: each render thread reuses one tile workspace (sampler, sums, path
// batch) for all its tiles, so no tile may see what the previous one left:
// every pixel has exactly its own spp samples and its AOVs, whichever tiles
// (edge tiles cut by the image border included) ran before it on that thread.
#include "render_fixture.h"

using namespace snowfx;
using namespace snowfx::test;

namespace {

// 40×24 pixels: the tiles of the last column are 8 wide and those of the
// last row 8 tall, so full tiles follow cut ones on the same thread. A plane
// seen from above, half of it covered by a second object (object ids 1, 2).
TestScene cut_tile_scene() {
    TestScene t(40, 24);
    t.scene.camera.position = {0, 2, 0};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.up = {0, 0, -1};
    t.scene.camera.fov = 0.6;
    t.material("ground", "diffuse").set("color", constant_texture(glm::dvec3(0.5)));
    t.mesh(quad(1000), "ground");
    t.mesh(quad(0.2f), "ground", glm::translate(glm::mat4(1), glm::vec3(0.2f, 0.1f, 0)), 2);
    t.light("sky");
    t.light("sun");
    return t;
}

}  // namespace

TEST(Tiles, ReusedWorkspacesCarryNothingFromTileToTile) {
    const TestScene t = cut_tile_scene();
    const int spp = 3;
    const render::Film one = t.render(spp, 5, 1);  // one workspace, all 6 tiles in a row
    const auto& count = layer(one, "spp");
    const auto& depth = layer(one, "depth");
    const auto& id = layer(one, "object_id");
    int ids[3] = {0, 0, 0};
    for (size_t p = 0; p < count.size(); ++p) {
        // Sums left over from an earlier tile would add its samples here.
        ASSERT_EQ(count[p], float(spp)) << "pixel " << p;
        // Every camera ray hits the quad 1.9 m below or the plane 2 m below,
        // at most 2·√(1 + tan²(half fov) (1 + aspect²)) = 2.33 m away at the corners.
        ASSERT_GT(depth[p], 1.85f) << "pixel " << p;
        ASSERT_LT(depth[p], 2.4f) << "pixel " << p;
        ASSERT_TRUE(id[p] == 1.0f || id[p] == 2.0f) << "pixel " << p << ": id " << id[p];
        ++ids[int(id[p])];
    }
    EXPECT_GT(ids[1], 0);
    EXPECT_GT(ids[2], 0);
    // Two threads take the tiles in another order and split them between two
    // workspaces: the film is the same bit for bit.
    const render::Film two = t.render(spp, 5, 2);
    for (const auto& [name, l] : one.layers) {
        const auto& other = layer(two, name);
        ASSERT_EQ(l.data.size(), other.size());
        EXPECT_EQ(0, std::memcmp(l.data.data(), other.data(), l.data.size() * sizeof(float))) << name;
    }
}
