// Splitting at a walk's exit (material_snow.cpp `exit_rays`): at the exits
// of walks entered past the camera ray's hit, n lattice rays of the exit
// lobe's density find the lights that only BSDF sampling finds (the constant
// sky beside a sun), and the exit lobe's own ray no longer counts them. The
// two estimators must have the same mean.
//
// Set-up (built facing +y, then placed by axis_placements): a diffuse floor
// (albedo 0.5) at the bottom of a trench between two thick snow blocks
// (0.3 m tall, 0.1 m apart); the camera looks straight down at the trench's
// floor and sees nothing else (a 7.5 cm field at 1.5 m). The floor sees the
// sky through the slot and the blocks' sides around it: most of its light
// comes from the sky through walks entered at depth 1 and deeper, whose
// exits are split. Lit by a constant sky of radiance 1 and a faint sun
// (irradiance 0.02: the sky's selection pmf is then 0, the case splitting
// handles). Stop 42's set-up (one block beside the spot, a field that also
// held the block's top, a sun of irradiance 1) had the split sky at 4 % of
// the image's light: a split 10 % off moved its mean by 0.14-0.80 of the
// tolerance, so that test could not see it (the power check below failed
// on it).
#include "render/render_fixture.h"
#include "scene_helpers.h"
#include "axis_placements.h"

#include "media/walk_counters.h"
#include "render/materials/material_registry.h"
#include "render/materials/subsurface.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

using namespace snowfx;
using namespace snowfx::test;

namespace {

struct Result {
    ImageStat stat;
    uint64_t split_exits = 0;  // exits whose sky was split
};

// A deliberately broken estimator, for the test's power: the snow material
// with every split exit's sky scaled by kBrokenScale (a weight 10 % off).
// Everything else is forwarded to the snow material unchanged.
constexpr float kBrokenScale = 1.1f;

class ScaledSplit : public render::Subsurface {
public:
    explicit ScaledSplit(const render::Subsurface* inner) : inner_(inner) {}
    render::SubsurfaceExit walk(const render::SurfaceHit& entry, const glm::vec3& wi, render::Sampler& sampler,
                                const render::ObjectTracer& object) const override {
        render::SubsurfaceExit ex = inner_->walk(entry, wi, sampler, object);
        ex.split_L *= kBrokenScale;
        return ex;
    }

private:
    const render::Subsurface* inner_;
};

class BrokenSplitSnow : public render::Material {
public:
    explicit BrokenSplitSnow(std::unique_ptr<render::Material> inner)
        : inner_(std::move(inner)), volume_(inner_->subsurface()) {}
    glm::vec3 eval(const render::SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi) const override {
        return inner_->eval(h, wo, wi);
    }
    float pdf(const render::SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi) const override {
        return inner_->pdf(h, wo, wi);
    }
    glm::vec3 eval_pdf(const render::SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi,
                       float* pdf_out) const override {
        return inner_->eval_pdf(h, wo, wi, pdf_out);
    }
    bool sample(const render::SurfaceHit& h, const glm::vec3& wo, float uc, glm::vec2 u,
                render::BSDFSample* s) const override {
        return inner_->sample(h, wo, uc, u, s);
    }
    void sample_many(int n, const render::SurfaceHit* const* hits, const glm::vec3* wo, const float* uc,
                     const glm::vec2* u, render::BSDFSample* out, uint8_t* ok) const override {
        inner_->sample_many(n, hits, wo, uc, u, out, ok);
    }
    glm::vec3 albedo(const render::SurfaceHit& h) const override { return inner_->albedo(h); }
    bool is_specular(const render::SurfaceHit& h) const override { return inner_->is_specular(h); }
    const render::Subsurface* subsurface() const override { return &volume_; }
    void bind(const render::MaterialBinding& b) override { inner_->bind(b); }

private:
    std::unique_ptr<render::Material> inner_;
    ScaledSplit volume_;
};

// Registers "snow_broken_split" (the snow's parameters) on first use: the
// snow material's own registration must have run first.
const std::string& broken_snow_type() {
    static const std::string name = [] {
        const render::MaterialType* snow = render::find_material_type("snow");
        if (!snow) throw std::runtime_error("the snow material is not registered");
        ParamTable own = snow->params;
        for (const auto& c : render::common_material_params())  // the registrar appends these again
            own.erase(std::remove_if(own.begin(), own.end(), [&](const ParamSpec& p) { return p.name == c.name; }),
                      own.end());
        const render::MaterialFactory make = snow->create;
        static render::MaterialRegistrar reg{"snow_broken_split", own,
                                             [make](const ParamSet& p, const render::MaterialContext& ctx) {
                                                 return std::unique_ptr<render::Material>(
                                                     std::make_unique<BrokenSplitSnow>(make(p, ctx)));
                                             }};
        return std::string("snow_broken_split");
    }();
    return name;
}

Result render_floor(int exit_rays, uint64_t seed, const glm::mat4& place, const std::string& snow_type = "snow") {
    TestScene t(16, 16);
    place_camera(t, place, {0, 1.5f, 0}, {0, 0, 0}, {0, 0, -1}, 0.05);
    t.material("floor", "diffuse").set("color", constant_texture(glm::dvec3(0.5)));
    ParamSet& m = t.material("snow", snow_type);
    set(m, "mode", std::string("coefficients"));
    set(m, "sigma_t", glm::dvec3(1000.0));  // mean free path 1 mm
    set(m, "albedo", glm::dvec3(0.999));
    set(m, "g", 0.85);
    set(m, "specular", 0.0);
    set(m, "exit_rays", int64_t(exit_rays));
    t.light("sky");  // radiance 1
    ParamSet& sun = t.light("sun");
    sun.set("elevation", 50.0);
    sun.set("irradiance", 0.02);
    t.mesh(box({4, 1, 4}), "floor", place * glm::translate(glm::mat4(1), glm::vec3(0, -0.5f, 0)), 1);
    for (const float x : {-0.3f, 0.3f})
        t.mesh(box({0.5, 0.3, 0.5}), "snow", place * glm::translate(glm::mat4(1), glm::vec3(x, 0.15f, 0)), 2);
    media::global_walk_counters().reset();
    const render::Film f = t.render(256, seed);
    Result r;
    r.stat = image_stat(f, 1);
    r.split_exits = media::global_walk_counters().split_exits();
    return r;
}

}  // namespace

// Tolerance: the two renders are independent (other seeds), so their
// difference has variance se_a² + se_b², each se from the film's per-pixel
// variance of the mean (image_stat); 3 of its standard deviations.
//
// Power: the same test must fail on a wrong split. With 4 exit rays the
// split is rendered a second time on the same seed with the split exits'
// sky scaled by 1.1 (kBrokenScale, snow_broken_split): the same paths, so
// the two differ by 0.1 x the split sky exactly, which gives its share of
// the light (0.47-0.48 here; printed). The broken render must then fail
// the mean test: a shift of ~4.7 % of the mean against a tolerance of
// ~2 % (se ~0.5 %); measured 2.0-2.9 tolerances in the seven placements
// (the correct splits: 0.07-0.60), so a miss would need an error of
// 3 se or more.
TEST(ExitSplit, SplitExitsKeepTheMeanInEveryCoordinatePlaneAndFarAway) {
    uint64_t seed = 41;
    const std::string& broken = broken_snow_type();
    for (const auto& [where, place] : axis_placements(glm::vec3(7000, -4000, 6000), "oblique, 1e4 m away")) {
        const Result plain = render_floor(0, ++seed, place);
        EXPECT_EQ(plain.split_exits, 0u) << "facing " << where;
        // A useful check, not a bound: the test has the power the comment above says.
        EXPECT_LT(plain.stat.se, 0.0075 * plain.stat.mean) << "facing " << where;
        for (const int n : {1, 4}) {
            const uint64_t s = ++seed;
            const Result split = render_floor(n, s, place);
            const double tol = 3 * std::sqrt(plain.stat.se * plain.stat.se + split.stat.se * split.stat.se);
            EXPECT_NEAR(split.stat.mean, plain.stat.mean, tol)
                << "facing " << where << ", " << n << " exit rays: split " << split.stat.mean << " +- "
                << split.stat.se << ", one exit ray " << plain.stat.mean << " +- " << plain.stat.se;
            EXPECT_GT(split.split_exits, 1000u) << "facing " << where << ": few exits were split";
            if (n != 4) continue;
            const Result wrong = render_floor(n, s, place, broken);
            const double wrong_tol = 3 * std::sqrt(plain.stat.se * plain.stat.se + wrong.stat.se * wrong.stat.se);
            const double share = (wrong.stat.mean - split.stat.mean) / (kBrokenScale - 1) / split.stat.mean;
            EXPECT_GT(std::abs(wrong.stat.mean - plain.stat.mean), wrong_tol)
                << "facing " << where << ": a split 10 % off passes the mean test (" << wrong.stat.mean
                << " against " << plain.stat.mean << ", tolerance " << wrong_tol << "; the split sky is " << share
                << " of the light)";
            std::printf("facing %s: split sky %.3f of the light; split 10 %% off: |d| / tolerance %.2f; "
                        "the split: %.2f\n",
                        where.c_str(), share, std::abs(wrong.stat.mean - plain.stat.mean) / wrong_tol,
                        std::abs(split.stat.mean - plain.stat.mean) / tol);
        }
    }
}
