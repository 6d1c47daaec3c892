// The subsurface hook: a test material doing an ω = 1 isotropic random walk
// inside its closed object behind an index-matched boundary. Under a uniform
// environment of radiance 1 every pixel must be exactly 1 (furnace), which
// needs the object-only tracer, exit handling and NEE at the exit to agree.
#include "render/materials/material_registry.h"
#include "render/sampling/sampling.h"
#include "render_fixture.h"

using namespace snowfx;
using namespace snowfx::render;
using namespace snowfx::test;

namespace {

class Walk : public Subsurface {
public:
    explicit Walk(float sigma_t) : sigma_t_(sigma_t) {}
    SubsurfaceExit walk(const SurfaceHit&, const glm::vec3& wi, Sampler& sampler,
                        const ObjectTracer& object) const override {
        SubsurfaceExit ex;
        glm::dvec3 o = object.entry_point(), d = glm::normalize(glm::dvec3(wi));
        for (int bounce = 0; bounce < 100000; ++bounce) {
            const double step = -std::log(1 - sampler.get1d()) / sigma_t_;
            SurfaceHit h;
            double t;
            if (object.intersect(o, d, step, bounce == 0, &h, &t)) {
                ex.exited = true;
                ex.hit = h;
                ex.weight = glm::vec3(1);
                ex.bounces = bounce;
                return ex;
            }
            o += step * d;
            d = glm::dvec3(sample_uniform_sphere(sampler.get2d()));
        }
        return ex;
    }

private:
    float sigma_t_;
};

class IndexMatched : public Material {
public:
    glm::vec3 eval(const SurfaceHit&, const glm::vec3&, const glm::vec3&) const override { return glm::vec3(0); }
    float pdf(const SurfaceHit&, const glm::vec3&, const glm::vec3&) const override { return 0; }
    bool sample(const SurfaceHit&, const glm::vec3& wo, float, glm::vec2, BSDFSample* s) const override {
        s->wi = -wo;  // straight through
        s->pdf = 1;
        s->weight = glm::vec3(1);
        s->f = glm::vec3(1 / std::abs(wo.z));
        s->specular = true;
        return true;
    }
    glm::vec3 albedo(const SurfaceHit&) const override { return glm::vec3(1); }
    bool is_specular(const SurfaceHit&) const override { return true; }
    const Subsurface* subsurface() const override { return &walk_; }

private:
    Walk walk_{8.0f};
};

MaterialRegistrar reg{"test_walk", {}, [](const ParamSet&, const MaterialContext&) {
                          return std::make_unique<IndexMatched>();
                      }};

}  // namespace

TEST(Subsurface, ConservativeWalkInFurnaceRendersOne) {
    for (bool instanced : {false, true}) {
        TestScene t(16, 16);
        t.scene.camera.position = {0, 0, 2.5};
        t.scene.camera.look_at = {0, 0, 0};
        t.scene.camera.fov = 0.45;
        t.scene.render.max_depth = 32;
        t.material("walk", "test_walk");
        auto sphere = uv_sphere(0.5f, 48);
        const glm::mat4 xf = glm::scale(glm::mat4(1), glm::vec3(1.6f));
        if (instanced) {
            InstanceSet is;
            is.name = "walk";
            is.prototypes.push_back({sphere, "walk"});
            is.prototype_ids = {0};
            is.transforms = {xf};
            t.geometry.instances.push_back(is);
        } else {
            t.mesh(sphere, "walk", xf);
        }
        t.light("sky");
        const render::Film f = t.render(16);
        // Pixels that see the sphere still see exactly 1.
        for (int c = 0; c < 3; ++c) {
            const ImageStat s = image_stat(f, c);
            EXPECT_NEAR(s.mean, 1.0, 4 * s.se + 1e-6) << (instanced ? "instanced" : "mesh") << " se " << s.se;
        }
        // The walk really happened: the centre pixel has variance (a direct view of the sky has none).
        const int centre = 8 * 16 + 8;
        EXPECT_GT(layer(f, "variance")[3 * centre], 0.0f);
    }
}
