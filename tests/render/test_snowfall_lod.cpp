// Particle snowfall's level of detail (particle_lod.h, snowfall_haze.h):
// the split by pixel footprint, the haze's extinction against the analytic
// transmittance exp(−n⟨A|n·ω|⟩L), flakes picked in proportion to their
// cross-section, and unbiased switches: a slab of flakes at each switch
// distance rendered as meshes, as discs and as haze agrees within image
// statistics (block means: the realisation's noise included); determinism
// with discs and haze; a single flake's streak is velocity × shutter long.
#include "render_fixture.h"
#include "snowfx/common/constants.h"

#include "render/frame_scene.h"
#include "render/geometry/particle_lod.h"
#include "render/integrator/snowfall_haze.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace snowfx;
using namespace snowfx::render;
using namespace snowfx::test;

namespace {

using snowfx::common::kPi;

// A closed hexagonal plate in the x–y plane: tip-to-tip diameter d, thickness d/aspect.
std::shared_ptr<TriangleMesh> hex_plate(float d, float aspect) {
    auto m = std::make_shared<TriangleMesh>();
    m->name = "plate";
    const float r = d / 2, h = d / aspect / 2;
    for (float z : {h, -h}) {
        m->positions.push_back({0, 0, z});
        for (int k = 0; k < 6; ++k)
            m->positions.push_back({r * std::cos(k * float(kPi) / 3), r * std::sin(k * float(kPi) / 3), z});
    }
    for (int k = 0; k < 6; ++k) {
        const uint32_t a = 1 + k, b = 1 + (k + 1) % 6;
        m->indices.insert(m->indices.end(), {0, a, b});              // top, +z
        m->indices.insert(m->indices.end(), {7, 7 + b, 7 + a});      // bottom, −z
        m->indices.insert(m->indices.end(), {a, 7 + a, 7 + b, a, 7 + b, b});  // wall
    }
    return m;
}
float hexagon_area(float d) { return float(3 * std::sqrt(3.0) / 2) * (d / 2) * (d / 2); }

glm::mat3 uniform_rotation(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    const double u1 = u(rng), u2 = u(rng), u3 = u(rng), a = std::sqrt(1 - u1), b = std::sqrt(u1);
    const double x = a * std::sin(2 * kPi * u2), y = a * std::cos(2 * kPi * u2), z = b * std::sin(2 * kPi * u3),
                 w = b * std::cos(2 * kPi * u3);
    return glm::mat3(glm::dmat3(1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y), 2 * (x * y - w * z),
                                1 - 2 * (x * x + z * z), 2 * (y * z + w * x), 2 * (x * z + w * y), 2 * (y * z - w * x),
                                1 - 2 * (x * x + y * y)));
}

// Flakes (hex plates of diameter d) placed uniformly in a box, tumbling
// (uniform orientations), still; the medium record says so.
void add_snowfall(FrameGeometry& g, int n, glm::vec3 lo, glm::vec3 hi, float d, float disc_pixels, float medium_pixels,
                  uint64_t seed, const std::string& material = "flake") {
    InstanceSet is;
    is.name = "snow";
    is.prototypes.push_back({hex_plate(d, 200), material});
    is.motion_steps = 1;
    is.object_id = 7;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    for (int i = 0; i < n; ++i) {
        glm::mat4 xf(uniform_rotation(rng));
        xf[3] = glm::vec4(lo + (hi - lo) * glm::vec3(u(rng), u(rng), u(rng)), 1);
        is.prototype_ids.push_back(0);
        is.transforms.push_back(xf);
    }
    ParticleMedium m;
    m.name = "snow";
    m.instances = g.instances.size();
    m.particle_min = m.medium_min = lo;
    m.particle_max = m.medium_max = hi;
    const glm::vec3 size = hi - lo;
    m.number_density = n / (double(size.x) * size.y * size.z);
    m.prototype_discs = {{hexagon_area(d), 0, 0, 1}};
    m.disc_pixels = disc_pixels;
    m.medium_pixels = medium_pixels;
    g.instances.push_back(std::move(is));
    g.media.push_back(std::move(m));
}

HazeDesc haze(glm::vec3 lo, glm::vec3 hi, double density, std::vector<glm::vec4> discs) {
    HazeDesc h;
    h.name = "test";
    h.medium_min = h.particle_min = lo;
    h.medium_max = h.particle_max = hi;
    h.radius = 0;
    h.number_density = density;
    h.discs = std::move(discs);
    h.materials = {"flake"};
    h.material_of.assign(h.discs.size(), 0);
    return h;
}

// Per-block means of channel 0 over `blocks`×`blocks` square blocks.
std::vector<double> block_means(const Film& f, int blocks) {
    const auto& b = layer(f, "beauty");
    std::vector<double> out(size_t(blocks) * blocks, 0);
    const int bw = f.width / blocks, bh = f.height / blocks;
    for (int y = 0; y < bh * blocks; ++y)
        for (int x = 0; x < bw * blocks; ++x) out[size_t(y / bh) * blocks + x / bw] += b[3 * (size_t(y) * f.width + x)];
    for (double& v : out) v /= double(bw * bh);
    return out;
}

// t statistic of mean(a − b) over blocks (paired) or of mean(a) − μ.
double paired_t(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0, s = 0;
    const double n = double(a.size());
    for (size_t i = 0; i < a.size(); ++i) m += (a[i] - b[i]) / n;
    for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i] - m) * (a[i] - b[i] - m);
    return m / std::sqrt(s / (n - 1) / n);
}
double mean_of(const std::vector<double>& a) {
    double m = 0;
    for (double v : a) m += v;
    return m / double(a.size());
}
double se_of(const std::vector<double>& a) {
    const double m = mean_of(a);
    double s = 0;
    for (double v : a) s += (v - m) * (v - m);
    return std::sqrt(s / (double(a.size()) - 1) / double(a.size()));
}

// Camera at the origin looking down −z, pinhole, `fov` radians, a constant sky of radiance 1.
TestScene slab_scene(int size, double fov, double albedo) {
    TestScene t(size, size);
    t.scene.camera.position = {0, 0, 0};
    t.scene.camera.look_at = {0, 0, -1};
    t.scene.camera.fov = fov;
    t.scene.render.max_depth = 6;
    t.material("flake", "diffuse").set("color", constant_texture(glm::dvec3(albedo)));
    t.light("sky").set("radiance", glm::dvec3(1.0));
    return t;
}

}  // namespace

// Which instance goes where: meshes while their bounding sphere spans
// disc_pixels, discs up to the haze distance (mean bounding diameter at
// medium_pixels), haze beyond; the discs carry the prototype's area and its
// normal through the instance transform.
TEST(ParticleLod, SplitsByPixelFootprint) {
    FrameGeometry g;
    const float d = 0.004f;  // bounding radius 2 mm
    add_snowfall(g, 0, {-1, -1, -100}, {1, 1, 0}, d, 3, 0.5, 1);
    InstanceSet& is = g.instances[0];
    for (float z : {0.5f, 1.0f, 2.0f, 4.0f, 8.0f, 15.0f}) {
        glm::mat4 xf = glm::scale(glm::mat4(1), glm::vec3(2.0f));  // 8 mm flakes
        xf = glm::rotate(glm::mat4(1), 0.7f, glm::vec3(1, 0, 0)) * xf;
        xf[3] = glm::vec4(0, 0, -z, 1);
        is.prototype_ids.push_back(0);
        is.transforms.push_back(xf);
    }
    g.media[0].number_density = 100;
    ParticleView v;
    v.pixel_angle = 1e-3f;  // 1 mrad per pixel: an 8 mm flake spans 8/z px (z in m)
    const LodFrame lod = apply_particle_lod(g, v);
    // 8/z >= 3 for z <= 2.67: meshes at 0.5, 1, 2; haze distance 8 mm / (0.5 · 1 mrad) = 16 m: discs at 4, 8, 15.
    EXPECT_EQ(lod.instances_kept, 3u);
    EXPECT_EQ(lod.instances_as_discs, 3u);
    EXPECT_EQ(lod.instances_in_haze, 0u);
    ASSERT_EQ(lod.geometry.discs.size(), 1u);
    const DiscSet& ds = lod.geometry.discs[0];
    ASSERT_EQ(ds.count(), 3u);
    EXPECT_NEAR(ds.xyzr[0].w, 2 * std::sqrt(hexagon_area(d) / kPi), 1e-7);
    const glm::vec3 n = glm::normalize(glm::mat3(glm::rotate(glm::mat4(1), 0.7f, glm::vec3(1, 0, 0))) * glm::vec3(0, 0, 1));
    EXPECT_NEAR(glm::dot(ds.normals[0], n), 1.0f, 1e-5f);
    ASSERT_EQ(lod.hazes.size(), 1u);
    EXPECT_NEAR(lod.hazes[0].radius, 16.0f, 1e-3f);
    // Beyond 16 m: haze.
    glm::mat4 far = glm::scale(glm::mat4(1), glm::vec3(2.0f));
    far[3] = glm::vec4(0, 0, -30, 1);
    g.instances[0].prototype_ids.push_back(0);
    g.instances[0].transforms.push_back(far);
    EXPECT_EQ(apply_particle_lod(g, v).instances_in_haze, 1u);
    // No camera, no level of detail.
    EXPECT_EQ(render::build_frame_scene(slab_scene(8, 0.5, 0.5).scene, g)->hazes.size(), 0u);
}

// σ_t(ω) = n⟨A|n·ω|⟩: plates all facing up give n·A·|ω_y| (every direction,
// table and exact), tumbling plates n·A/2; the transmittance through the
// region (box minus the drawn ball) is exp(−σ_t·L) with L the metres inside.
TEST(SnowfallHaze, ExtinctionMatchesTheAnalyticTransmittance) {
    const float area = 2e-5f;
    const double n = 3000;
    const glm::vec3 lo(-50, 0, -40), hi(60, 20, 35);
    const SnowfallHaze flat(haze(lo, hi, n, {glm::vec4(0, 1, 0, area)}), [](const std::string&) { return 1; });
    std::mt19937_64 rng(3);
    std::vector<glm::vec4> tumbling;
    for (int i = 0; i < 16384; ++i) tumbling.emplace_back(uniform_rotation(rng) * glm::vec3(0, 0, 1), area);
    const SnowfallHaze tumble(haze(lo, hi, n, tumbling), [](const std::string&) { return 1; });
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 200; ++i) {
        glm::vec3 w(u(rng), u(rng), u(rng));
        if (glm::length(w) < 0.1f) continue;
        w = glm::normalize(w);
        EXPECT_NEAR(flat.sigma_t(w), n * area * std::abs(w.y), 1e-4 * n * area);
        EXPECT_NEAR(flat.sigma_t_exact(w), n * area * std::abs(w.y), 1e-9);
        // 16384 random normals: ⟨|cos|⟩ = ½ within sampling error (s.d. of |cos| 0.29 / 128); table within 0.5 %.
        EXPECT_NEAR(tumble.sigma_t_exact(w) / (n * area), 0.5, 4 * 0.29 / 128);
        EXPECT_NEAR(tumble.sigma_t(w), tumble.sigma_t_exact(w), 5e-3 * tumble.sigma_t_exact(w));
        // A ray from inside the box, not unit: t is in units of |d|.
        Ray r;
        r.o = glm::vec3(3, 7, -2);
        r.d = 2.5f * w;
        // Distance to the box along w.
        float exit = 1e30f;
        for (int k = 0; k < 3; ++k)
            if (w[k] != 0) exit = std::min(exit, ((w[k] > 0 ? hi[k] : lo[k]) - r.o[k]) / w[k]);
        for (float len : {1.0f, 10.0f, 1e4f}) {
            const float inside = std::min(len, exit);
            EXPECT_NEAR(flat.transmittance(r, len / 2.5f), std::exp(-n * area * std::abs(w.y) * inside), 2e-5)
                << "w " << w.x << " " << w.y << " " << w.z << " len " << len;
        }
    }
    // The drawn ball is cut out: a ray through its centre loses 2 radii of medium.
    HazeDesc cut = haze(lo, hi, n, {glm::vec4(0, 1, 0, area)});
    cut.centre = {0, 10, 0};
    cut.radius = 5;
    const SnowfallHaze holed(cut, [](const std::string&) { return 1; });
    Ray down;
    down.o = {0, 19, 0};
    down.d = {0, -1, 0};
    EXPECT_NEAR(holed.transmittance(down, 100), std::exp(-n * area * (19 - 10)), 1e-5);
    float t0[2], t1[2];
    ASSERT_EQ(holed.intervals(down, 100, t0, t1), 2);
    EXPECT_NEAR(t0[0], 0, 1e-5);
    EXPECT_NEAR(t1[0], 4, 1e-5);
    EXPECT_NEAR(t0[1], 14, 1e-5);
    EXPECT_NEAR(t1[1], 19, 1e-5);
}

// Free flight: scattered with probability 1 − T, at distances following the
// truncated exponential (KS); the flake met is picked ∝ A|n·ω| (binomial).
TEST(SnowfallHaze, FreeFlightAndFlakeChoiceFollowTheCrossSections) {
    const glm::vec3 lo(-10, -10, -10), hi(10, 10, 10);
    // Two families: normal +Y (area A), normal +X (area 3A); ω at 30° from +X in the x–y plane.
    const float A = 1e-4f;
    std::vector<glm::vec4> d;
    for (int i = 0; i < 500; ++i) d.emplace_back(0, 1, 0, A);
    for (int i = 0; i < 500; ++i) d.emplace_back(1, 0, 0, 3 * A);
    const SnowfallHaze h(haze(lo, hi, 50, d), [](const std::string&) { return 2; });
    Ray r;
    r.o = {-9, 0, 0};
    r.d = {float(std::cos(kPi / 6)), float(std::sin(kPi / 6)), 0};
    const double sigma = 50 * 0.5 * (A * 0.5 + 3 * A * std::cos(kPi / 6));
    EXPECT_NEAR(h.sigma_t(r.d), sigma, 1e-3 * sigma);
    const float tmax = 12;
    const double T = std::exp(-sigma * tmax);
    const int N = 20000;
    int scattered = 0, up = 0;
    std::vector<double> cdf_values;
    for (int i = 0; i < N; ++i) {
        const float u = (i + 0.5f) / N;
        float t;
        if (!h.sample_distance(r, tmax, u, &t)) continue;
        ++scattered;
        ASSERT_GE(t, 0);
        ASSERT_LE(t, tmax);
        cdf_values.push_back(-std::expm1(-sigma * t) / (1 - T));
        SurfaceHit hit;
        h.flake_hit(r, t, float(i) / N + 0.37f / N, &hit);
        EXPECT_EQ(hit.material, 2);
        EXPECT_LT(glm::dot(hit.ng, r.d), 0);  // faces the ray
        up += std::abs(hit.ng.y) > 0.5f;
    }
    EXPECT_NEAR(scattered, N * (1 - T), 1.5);  // u on a regular grid: exact up to one step
    // Distances: uniform CDF values (KS at 0.001).
    std::sort(cdf_values.begin(), cdf_values.end());
    double dks = 0;
    for (size_t i = 0; i < cdf_values.size(); ++i)
        dks = std::max({dks, cdf_values[i] - double(i) / cdf_values.size(), double(i + 1) / cdf_values.size() - cdf_values[i]});
    EXPECT_LT(dks, 1.949 / std::sqrt(double(cdf_values.size())));
    const double p_up = A * 0.5 / (A * 0.5 + 3 * A * std::cos(kPi / 6));
    EXPECT_NEAR(up, scattered * p_up, 4 * std::sqrt(scattered * p_up * (1 - p_up)));
}

// Black flakes in front of a sky of radiance 1: the image is the
// transmittance, exp(−n·A/2·L) for tumbling plates, through the haze.
TEST(SnowfallHaze, RenderedHazeHasTheAnalyticTransmittance) {
    TestScene t = slab_scene(32, 0.2, 0.0);
    const float d = 0.005f;
    const glm::vec3 lo(-3, -3, -12), hi(3, 3, -8);  // 4 m deep
    add_snowfall(t.geometry, 4000, lo, hi, d, 0, 1e9, 5);
    // Density so that τ = n·A/2·4 m ≈ 0.7.
    t.geometry.media[0].number_density = 0.7 / (hexagon_area(d) / 2 * 4);
    const Film f = t.render(16);
    const ImageStat s = image_stat(f, 0);
    // Rays cross 4 m / cos(angle off axis) of haze: average the analytic T over the pixels.
    double expected = 0;
    const auto& depth = layer(f, "depth");
    (void)depth;
    const double tan_half = std::tan(0.1);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const double sx = (2 * (x + 0.5) / 32 - 1) * tan_half, sy = (1 - 2 * (y + 0.5) / 32) * tan_half;
            const double len = 4 * std::sqrt(1 + sx * sx + sy * sy);
            expected += std::exp(-0.7 / 4 * len);
        }
    expected /= 32 * 32;
    // The table's ⟨|cos|⟩ of the 4000 tumbling discs differs from ½ by its sampling error (~0.3 %).
    EXPECT_NEAR(s.mean, expected, 4 * s.se + 0.01 * expected);
}

// At each switch distance, the same snowfall as meshes, as discs and as
// haze: block means agree (paired for meshes vs discs, which share their
// places; haze against the expectation over places). Sunlit white flakes
// against a dim sky, so both their shading and their cross-section count.
TEST(ParticleLod, SwitchesAreUnbiased) {
    const int size = 32, blocks = 8;  // 4×4-pixel blocks: 64 paired block means
    const double fov = 0.1, sky = 0.25;
    const float d = 0.005f;
    const float pixel_angle = float(2 * std::tan(fov / 2) / size);
    struct Case { const char* name; float disc_pixels, medium_pixels; };
    // Mesh → disc at 3 px; disc → haze where the mean flake spans 0.5 px.
    for (const float switch_pixels : {3.0f, 0.5f}) {
        const float r = d / (switch_pixels * pixel_angle);  // the switch distance
        const float half = float(r * std::tan(fov / 2)) * 1.2f, depth = 0.25f * r;
        const glm::vec3 lo(-half, -half, -r - depth / 2), hi(half, half, -r + depth / 2);
        // τ ≈ 0.4 through the slab: n·(A/2)·depth = 0.4.
        const double n = 0.4 / (hexagon_area(d) / 2 * depth);
        const int count = int(n * (2 * half) * (2 * half) * depth);
        ASSERT_LT(count, 60000);
        std::vector<std::vector<double>> means;
        for (const Case c : {Case{"meshes", 0, 0}, Case{"discs", 1e9f, 0}, Case{"haze", 0, 1e9f}}) {
            TestScene t = slab_scene(size, fov, 0.8);
            t.scene.lights[0].params.set("radiance", glm::dvec3(sky));
            ParamSet& sun = t.light("sun");
            sun.set("elevation", 30.0);
            sun.set("irradiance", 5.0);
            add_snowfall(t.geometry, count, lo, hi, d, c.disc_pixels, c.medium_pixels, 11);
            const Film f = t.render(2);
            means.push_back(block_means(f, blocks));
        }
        const double tp = paired_t(means[0], means[1]);
        EXPECT_LT(std::abs(tp), 4.0) << "meshes vs discs at " << switch_pixels << " px: " << mean_of(means[0]) << " vs "
                                     << mean_of(means[1]);
        // Haze: the expectation over places; the meshes' block spread holds the places' noise.
        const double z = (mean_of(means[0]) - mean_of(means[2])) / std::hypot(se_of(means[0]), se_of(means[2]));
        EXPECT_LT(std::abs(z), 4.0) << "meshes vs haze at " << switch_pixels << " px: " << mean_of(means[0]) << " vs "
                                    << mean_of(means[2]);
        // And the flakes are visible at all: the sunlit slab is far brighter than the sky.
        EXPECT_GT(mean_of(means[0]), sky + 0.1) << count << " flakes";
    }
}

// Same scene, seed → the same image with discs and haze, whatever the threads.
TEST(ParticleLod, DeterministicWithDiscsAndHaze) {
    TestScene t = slab_scene(32, 0.3, 0.8);
    add_snowfall(t.geometry, 3000, {-1, -1, -6}, {1, 1, -2}, 0.005f, 3, 0.5, 2);
    t.geometry.media[0].medium_max = {3, 3, 0};  // haze beyond the box too
    t.geometry.media[0].medium_min = {-3, -3, -30};
    const Film a = t.render(4, 9, 1), b = t.render(4, 9, 2);
    EXPECT_EQ(layer(a, "beauty"), layer(b, "beauty"));
    EXPECT_EQ(layer(a, "depth"), layer(b, "depth"));
}

// One black flake facing the camera 1 m away, moving sideways at v during a
// 180° shutter at 24 fps (T = 1/48 s; the generator writes its two motion
// samples v·T apart, test_snowfall.cpp): along the row through its tips the
// image is the flake's chord d swept over v·T, a trapezoid whose plateau is
// d/(v·T) and whose half-maximum width is v·T.
TEST(Streak, LengthIsVelocityTimesShutter) {
    const int W = 200, H = 40;
    TestScene t(W, H);
    t.scene.camera.position = {0, 0, 0};
    t.scene.camera.look_at = {0, 0, -1};
    t.scene.camera.fov = 2 * std::atan(0.002);  // 4 mm high at 1 m: 0.1 mm per pixel
    t.scene.camera.shutter_open = 0;
    t.scene.camera.shutter_close = 0.5;
    t.scene.render.max_depth = 1;
    t.material("flake", "diffuse").set("color", constant_texture(glm::dvec3(0.0)));
    t.light("sky").set("radiance", glm::dvec3(1.0));
    const double v = 0.288, T = 0.5 / 24, vt = v * T;  // 6 mm
    const float d = 0.002f;
    InstanceSet is;
    is.name = "flake";
    is.prototypes.push_back({hex_plate(d, 200), "flake"});
    is.motion_steps = 2;
    glm::mat4 open(1.0f), close(1.0f);
    open[3] = glm::vec4(-float(vt) / 2, 0, -1, 1);
    close[3] = glm::vec4(float(vt) / 2, 0, -1, 1);
    is.prototype_ids = {0};
    is.transforms = {open, close};
    t.geometry.instances.push_back(is);
    const Film f = t.render(64);
    const auto& beauty = layer(f, "beauty");
    std::vector<double> cover(W);
    for (int x = 0; x < W; ++x) {
        double c = 0;
        for (int y = H / 2 - 1; y <= H / 2; ++y) c += 1 - beauty[3 * (size_t(y) * W + x)];
        cover[size_t(x)] = c / 2;
    }
    const double peak = *std::max_element(cover.begin(), cover.end());
    EXPECT_NEAR(peak, d / vt, 0.05);
    int first = -1, last = -1;
    for (int x = 0; x < W; ++x)
        if (cover[size_t(x)] >= 0.5 * peak) {
            if (first < 0) first = x;
            last = x;
        }
    const double px = 0.1e-3;  // m per pixel at 1 m
    EXPECT_NEAR((last - first + 1) * px, vt, 2 * px) << "half-maximum width " << (last - first + 1) << " px";
}
