// Environment importance sampling, motion blur, thin lens, cancellation and
// NaN handling.
#include "render/lights/light.h"
#include "render/materials/material_registry.h"
#include "render/sampling/sampling.h"
#include "scene/param_reader.h"
#include "render_fixture.h"
#include "snowfx/common/constants.h"

#include <OpenImageIO/imageio.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

using namespace snowfx;
using namespace snowfx::test;

namespace {

// Latitude-longitude HDR map: gradient sky, bright spot, dark ground.
std::string write_env(const std::string& name) {
    const int W = 128, H = 64;
    std::vector<float> px(W * H * 3);
    const glm::vec3 spot = glm::normalize(glm::vec3(0.5f, 0.6f, 0.4f));
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float th = float(snowfx::common::kPi) * (y + 0.5f) / H, ph = 2 * float(snowfx::common::kPi) * (x + 0.5f) / W;
            const glm::vec3 d{std::sin(th) * std::sin(ph), std::cos(th), std::sin(th) * std::cos(ph)};
            glm::vec3 c = d.y > 0 ? glm::vec3(0.3f, 0.5f, 1.0f) * (0.5f + d.y) : glm::vec3(0.1f, 0.08f, 0.05f);
            if (glm::dot(d, spot) > 0.98f) c = glm::vec3(50.0f, 45.0f, 40.0f);
            for (int k = 0; k < 3; ++k) px[3 * (y * W + x) + k] = c[k];
        }
    const std::string path = std::string(SNOWFX_TEST_TMP) + "/" + name;
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(W, H, 3, OIIO::TypeDesc::FLOAT);
    EXPECT_TRUE(out && out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data()) && out->close());
    return path;
}

TestScene sphere_on_ground() {
    TestScene t(24, 24);
    t.scene.camera.position = {0, 1.2, 3};
    t.scene.camera.look_at = {0, 0.4, 0};
    t.scene.camera.fov = 0.6;
    t.scene.render.max_depth = 6;
    t.material("m", "diffuse").set("color", constant_texture(glm::dvec3(0.7)));
    t.mesh(quad(20), "m");
    t.mesh(uv_sphere(0.5f, 32), "m", glm::translate(glm::mat4(1), glm::vec3(0, 0.5f, 0)), 2);
    return t;
}

double total_variance(const render::Film& f) {
    double v = 0;
    for (float x : layer(f, "variance")) v += x;
    return v;
}

}  // namespace

TEST(Environment, ImportanceAndUniformSamplingAgree) {
    const std::string env = write_env("env_test.exr");
    TestScene a = sphere_on_ground(), b = sphere_on_ground();
    a.light("environment").set("file", env);
    ParamSet& pb = b.light("environment");
    pb.set("file", env);
    pb.set("importance_sampling", false);
    const render::Film fa = a.render(32), fb = b.render(32);
    for (int c = 0; c < 3; ++c) {
        const ImageStat sa = image_stat(fa, c), sb = image_stat(fb, c);
        EXPECT_NEAR(sa.mean, sb.mean, 4 * std::sqrt(sa.se * sa.se + sb.se * sb.se)) << "channel " << c;
    }
    // Importance sampling of a map with a bright spot must reduce variance.
    EXPECT_LT(total_variance(fa), total_variance(fb));
}

TEST(Environment, MissingFileIsAClearError) {
    TestScene t = sphere_on_ground();
    t.light("environment").set("file", std::string("/nonexistent/sky.exr"));
    try {
        t.render(1);
        FAIL() << "expected an error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/lights/0"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("/nonexistent/sky.exr"), std::string::npos) << e.what();
    }
}

namespace {

// Black square of side w moving along x from -d/2 to +d/2 over the shutter,
// in front of a sky of radiance 1 (camera looks down -z). Returns the
// coverage (1 - beauty) of the centre row.
std::vector<double> streak_row(bool instanced, float d, float w, int W) {
    TestScene t(W, 8);
    t.scene.camera.position = {0, 0, 10};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.fov = 2 * std::atan(0.4 / 10.0);  // 0.8 m visible vertically at z = 0 over 8 px
    t.scene.camera.shutter_open = 0;
    t.scene.camera.shutter_close = 0.5;
    t.scene.render.max_depth = 1;
    t.material("black", "diffuse").set("color", constant_texture(glm::dvec3(0)));
    t.light("sky");
    auto sq = std::make_shared<TriangleMesh>();
    const float h = w / 2;
    sq->positions = {{-h, -1, 0}, {h, -1, 0}, {h, 1, 0}, {-h, 1, 0}};
    sq->indices = {0, 1, 2, 0, 2, 3};
    const glm::mat4 m0 = glm::translate(glm::mat4(1), glm::vec3(-d / 2, 0, 0));
    const glm::mat4 m1 = glm::translate(glm::mat4(1), glm::vec3(d / 2, 0, 0));
    if (instanced) {
        InstanceSet is;
        is.name = "moving";
        is.prototypes.push_back({sq, "black"});
        is.prototype_ids = {0};
        is.motion_steps = 2;
        is.transforms = {m0, m1};
        t.geometry.instances.push_back(is);
    } else {
        t.mesh(sq, "black");
        t.geometry.meshes.back().placement.motion = {m0, m1};
    }
    const render::Film f = t.render(64);
    std::vector<double> row(W);
    for (int x = 0; x < W; ++x) row[x] = 1 - layer(f, "beauty")[3 * (4 * W + x)];
    return row;
}

}  // namespace

TEST(MotionBlur, StreakLengthIsTheDisplacementOverTheShutter) {
    const int W = 100;  // 10 m wide image at z = 0: 0.1 m per pixel
    for (bool instanced : {false, true}) {
        const float d = 3.0f, w = 1.0f;
        const std::vector<double> row = streak_row(instanced, d, w, W);
        int first = -1, last = -1;
        double area = 0;
        for (int x = 0; x < W; ++x) {
            if (row[x] > 0.03) { if (first < 0) first = x; last = x; }
            area += row[x];
        }
        const double px = 0.1;
        EXPECT_NEAR((last - first + 1) * px, d + w, 2.5 * px) << (instanced ? "instance" : "mesh");
        // Coverage integrates to the object's width whatever the motion (64 spp binomial noise).
        EXPECT_NEAR(area * px, w, 0.08) << (instanced ? "instance" : "mesh");
        // Middle of the streak: covered a fraction w/d of the time.
        EXPECT_NEAR(row[W / 2], w / d, 0.15);
    }
}

TEST(ThinLens, DefocusBlurMatchesCircleOfConfusion) {
    // Black half-plane x < 0 at depth z; lens radius A focused at f. Blur radius
    // in pixels: R = A |1/f - 1/z| · H / (2 tan(fov/2)).
    auto transition_width = [](double aperture, double focus) {
        TestScene t(64, 64);
        t.scene.camera.type = "thin_lens";
        t.scene.camera.position = {0, 0, 4};
        t.scene.camera.look_at = {0, 0, 0};
        t.scene.camera.fov = 0.5;
        t.scene.camera.aperture = aperture;
        t.scene.camera.focus_distance = focus;
        t.scene.render.max_depth = 1;
        t.material("black", "diffuse").set("color", constant_texture(glm::dvec3(0)));
        t.light("sky");
        auto m = std::make_shared<TriangleMesh>();
        m->positions = {{-10, -10, 0}, {0, -10, 0}, {0, 10, 0}, {-10, 10, 0}};
        m->indices = {0, 1, 2, 0, 2, 3};
        t.mesh(m, "black");
        const render::Film f = t.render(64);
        int n = 0;
        for (int y = 16; y < 48; y += 8)
            for (int x = 0; x < 64; ++x) {
                const double c = 1 - layer(f, "beauty")[3 * (y * 64 + x)];
                n += (c > 0.05 && c < 0.95);
            }
        return n / 4.0;
    };
    const double tan_half = std::tan(0.25);
    const double A = 0.05, f = 2.0, z = 4.0;
    const double R = A * std::abs(1 / f - 1 / z) * 64 / (2 * tan_half);
    const double sharp = transition_width(A, z), blurred = transition_width(A, f);
    EXPECT_LE(sharp, 2.0);
    // A disc's edge profile rises over 2R; 5 %..95 % of it spans about 1.6 R.
    EXPECT_NEAR(blurred, 1.6 * R, 0.2 * R + 2) << "R = " << R;
}

TEST(Robustness, CancelReturnsPartialFilm) {
    TestScene t = sphere_on_ground();
    t.light("sky");
    std::atomic<bool> cancel{false};
    render::FrameJob job;
    job.scene = &t.scene;
    job.geometry = &t.geometry;
    job.camera = t.scene.camera;
    job.spp = 4;
    job.threads = 1;
    job.cancel = &cancel;
    job.progress = [&](double) { cancel = true; };  // stop after the first tile
    const render::Film f = render::render_frame(job);
    EXPECT_TRUE(f.partial);
    EXPECT_EQ(f.metadata.at("snowfx:partial"), "1");
    int rendered = 0, missing = 0;
    for (float s : layer(f, "spp")) (s > 0 ? rendered : missing)++;
    EXPECT_GT(rendered, 0);
    EXPECT_GT(missing, 0);
}

namespace {
// A material whose value is NaN for one in four directions: the film must
// count those samples and keep them out of the image.
class NanMaterial : public render::Material {
public:
    glm::vec3 eval(const render::SurfaceHit&, const glm::vec3&, const glm::vec3&) const override { return glm::vec3(0); }
    float pdf(const render::SurfaceHit&, const glm::vec3&, const glm::vec3&) const override { return 0; }
    bool sample(const render::SurfaceHit&, const glm::vec3& wo, float uc, glm::vec2, render::BSDFSample* s) const override {
        s->wi = {-wo.x, -wo.y, wo.z};
        s->pdf = 1;
        s->specular = true;
        s->weight = glm::vec3(uc < 0.25f ? std::nanf("") : 0.5f);
        s->f = s->weight;
        return true;
    }
    glm::vec3 albedo(const render::SurfaceHit&) const override { return glm::vec3(0.5f); }
    bool is_specular(const render::SurfaceHit&) const override { return true; }
};
render::MaterialRegistrar nan_reg{"test_nan", {},
                                  [](const ParamSet&, const render::MaterialContext&) {
                                      return std::make_unique<NanMaterial>();
                                  }};
}  // namespace

TEST(Robustness, NanSamplesAreCountedAndKeptOut) {
    TestScene t(8, 8);
    t.scene.camera.position = {0, 2, 0};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.up = {0, 0, -1};
    t.material("nan", "test_nan");
    t.mesh(quad(100), "nan");
    t.light("sky");
    const render::Film f = t.render(64);
    EXPECT_GT(f.nan_samples, 0u);
    EXPECT_LT(f.nan_samples, 64u * 64u);
    for (float v : layer(f, "beauty")) {
        EXPECT_TRUE(std::isfinite(v));
        EXPECT_NEAR(v, 0.5f, 1e-6f);  // every finite sample: 0.5 × sky 1
    }
    double spp = 0;
    for (float s : layer(f, "spp")) spp += s;
    EXPECT_EQ(uint64_t(spp) + f.nan_samples, 64u * 64u);
}

// Next-event estimation samples the sun for a batch of lanes with one
// sample_many() call (eight lanes per SIMD instruction): each lane must get
// sample()'s direction alone, bit for bit, across chunk boundaries (150
// lanes), and every direction must be a unit vector inside the disc with a
// uniform spread: the mean cosine to the sun's axis of a uniform cone is
// (1 + cos α) / 2, checked to 4 standard errors.
TEST(Sun, SampleManyIsSampleLaneByLaneAndUniformInTheDisc) {
    using namespace snowfx::render;
    const LightType* type = find_light_type("sun");
    ASSERT_NE(type, nullptr);
    ParamSet p = default_params(type->params);
    p.set("elevation", 35.0);
    p.set("azimuth", 60.0);
    p.set("angular_diameter", 10.0);  // wide, so that the spread is measurable
    const std::unique_ptr<Light> sun = type->create(p, LightContext{});
    const glm::vec3 axis = sun_direction(p);
    const float cos_max = std::cos(5.0f * kPi / 180);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> U(0, 1);
    const int n = 150;
    SurfaceHit hit;
    std::vector<const SurfaceHit*> refs(n, &hit);
    std::vector<glm::vec2> u(n);
    for (glm::vec2& v : u) v = {U(rng), U(rng)};
    std::vector<LightSample> batch(n);
    std::vector<LightSample*> out(n);
    for (int k = 0; k < n; ++k) out[k] = &batch[k];
    double sum = 0, sum2 = 0;
    for (int round = 0; round < 40; ++round) {
        if (round > 0)
            for (glm::vec2& v : u) v = {U(rng), U(rng)};
        sun->sample_many(n, refs.data(), u.data(), out.data());
        for (int k = 0; k < n; ++k) {
            LightSample alone;
            ASSERT_TRUE(sun->sample(hit, u[k], &alone));
            ASSERT_EQ(std::memcmp(&batch[k].wi, &alone.wi, sizeof alone.wi), 0)
                << "lane " << k << ": batch - alone = " << batch[k].wi.x - alone.wi.x << ", "
                << batch[k].wi.y - alone.wi.y << ", " << batch[k].wi.z - alone.wi.z;
            ASSERT_EQ(batch[k].pdf, alone.pdf);
            ASSERT_NEAR(glm::length(alone.wi), 1.0f, 1e-6f);
            const double c = glm::dot(alone.wi, axis);
            ASSERT_GE(c, cos_max - 1e-6) << "lane " << k << " outside the disc";
            sum += c;
            sum2 += c * c;
        }
    }
    const double N = 40.0 * n, mean = sum / N, se = std::sqrt((sum2 / N - mean * mean) / N);
    EXPECT_NEAR(mean, (1 + cos_max) / 2, 4 * se);
}
