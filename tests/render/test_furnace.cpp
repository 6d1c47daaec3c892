// White-furnace tests (docs/render-tests.md): exact answers of 1.
#include "render_fixture.h"
#include "snowfx/common/constants.h"

using namespace snowfx;
using namespace snowfx::test;

namespace {
void expect_one(const render::Film& f) {
    for (int c = 0; c < 3; ++c) {
        const ImageStat s = image_stat(f, c);
        ASSERT_GT(s.se, 0) << "no variance measured";
        EXPECT_NEAR(s.mean, 1.0, 4 * s.se) << "channel " << c << " se " << s.se;
    }
    EXPECT_EQ(f.nan_samples + f.inf_samples, 0u);
}
}  // namespace

TEST(Furnace, AlbedoOneSphereUnderUniformEnvironmentRendersOne) {
    expect_one(furnace_sphere_under_sky(24).render(16));
}

TEST(Furnace, InsideEmissiveClosedSphereRendersOne) {
    expect_one(furnace_inside_emissive_sphere(16).render(32));
}

TEST(Furnace, PointLightOfIntensityPiAtCentreOfUnitSphereRendersOne) {
    // E = π / r² on the wall, Kd = 0.5: direct 0.5, geometric series -> 1.
    // The tessellated sphere is slightly smaller than r = 1: use a fine mesh.
    TestScene t(16, 16);
    t.scene.camera.position = {0, 0, 0.3};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.fov = 1.2;
    t.scene.render.max_depth = 100;
    t.material("wall", "diffuse").set("color", constant_texture(glm::dvec3(0.5)));
    t.mesh(uv_sphere(1, 256, true), "wall");
    ParamSet& p = t.light("point");
    p.set("position", glm::dvec3(0));
    p.set("intensity", snowfx::common::kPi);
    const render::Film f = t.render(32);
    // Tessellation: vertices on r = 1, face centres at r >= cos²(π/256): < 2e-4 relative.
    for (int c = 0; c < 3; ++c) {
        const ImageStat s = image_stat(f, c);
        EXPECT_NEAR(s.mean, 1.0, 4 * s.se + 5e-4) << "se " << s.se;
    }
}

TEST(Furnace, InstancedAndFlattenedGeometryAgree) {
    // Same sphere as a static mesh and as an instance of a prototype scaled 2x.
    auto proto = uv_sphere(0.5f, 32);
    TestScene a(24, 24), b(24, 24);
    for (TestScene* t : {&a, &b}) {
        t->scene.camera.position = {0, 1, 4};
        t->scene.camera.look_at = {0, 0.5, 0};
        t->scene.camera.fov = 0.6;
        t->material("m", "diffuse");
        t->mesh(quad(50), "m");
        t->light("sky");
        t->light("sun");
    }
    const glm::mat4 xf = glm::scale(glm::translate(glm::mat4(1), glm::vec3(0, 1, 0)), glm::vec3(2));
    a.mesh(proto, "m", xf, 2);
    InstanceSet is;
    is.name = "inst";
    is.prototypes.push_back({proto, "m"});
    is.prototype_ids = {0};
    is.transforms = {xf};
    is.object_id = 2;
    b.geometry.instances.push_back(is);
    const render::Film fa = a.render(16), fb = b.render(16);
    for (int c = 0; c < 3; ++c) {
        const ImageStat sa = image_stat(fa, c), sb = image_stat(fb, c);
        EXPECT_NEAR(sa.mean, sb.mean, 4 * std::sqrt(sa.se * sa.se + sb.se * sb.se));
    }
    // Same normals and depths (geometry identical up to float rounding).
    const auto &na = layer(fa, "normal"), &nb = layer(fb, "normal");
    double diff = 0;
    for (size_t i = 0; i < na.size(); ++i) diff = std::max(diff, double(std::abs(na[i] - nb[i])));
    EXPECT_LT(diff, 1e-3);
}

TEST(Furnace, MillimetreInstancedFlakeAndHundredMetreTerrainInOneScene) {
    // Self-intersection offsets must work at both scales at once: a 1 mm
    // albedo-1 sphere (instance of a unit prototype scaled by 1e-3, 30 m from
    // the origin) renders 1 under a uniform sky, beside a 100 m plane below it.
    TestScene t(16, 16);
    const glm::vec3 c(30.0f, 5.0f, -20.0f);
    t.scene.camera.position = glm::dvec3(c) + glm::dvec3(0, 0, 0.004);
    t.scene.camera.look_at = glm::dvec3(c);
    t.scene.camera.fov = 0.2;
    t.scene.render.max_depth = 64;
    t.material("white", "diffuse").set("color", constant_texture(glm::dvec3(1)));
    t.mesh(quad(100), "white", glm::translate(glm::mat4(1), glm::vec3(0, -1000, 0)));  // far below: not seen
    InstanceSet is;
    is.name = "flake";
    is.prototypes.push_back({uv_sphere(1.0f, 32), "white"});
    is.prototype_ids = {0};
    is.transforms = {glm::scale(glm::translate(glm::mat4(1), c), glm::vec3(1e-3f))};
    t.geometry.instances.push_back(is);
    t.light("sky");
    const render::Film f = t.render(16);
    for (int c2 = 0; c2 < 3; ++c2) {
        const ImageStat s = image_stat(f, c2);
        EXPECT_NEAR(s.mean, 1.0, 4 * s.se + 1e-6) << "se " << s.se;
    }
    // The flake fills the centre of the image.
    EXPECT_LT(layer(f, "depth")[8 * 16 + 8], 0.004f);
}
