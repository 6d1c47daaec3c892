// Instancing in the renderer (issue 8): instanced and flattened renders of
// the same flakes agree statistically, and the scene's memory grows per
// instance, not per prototype triangle.
#include "render/api.h"
#include "render/frame_scene.h"
#include "scene/param_reader.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <string>

extern char** environ;

namespace snowfx {
namespace {

// Closed unit icosphere (radius 1) subdivided `levels` times: 20·4^levels triangles.
std::shared_ptr<TriangleMesh> icosphere(int levels) {
    auto m = std::make_shared<TriangleMesh>();
    const float t = (1 + std::sqrt(5.0f)) / 2;
    m->positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    m->indices = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
                  3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (int l = 0; l < levels; ++l) {
        std::vector<uint32_t> next;
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            m->positions.push_back(0.5f * (m->positions[a] + m->positions[b]));
            return mid[key] = uint32_t(m->positions.size() - 1);
        };
        for (size_t i = 0; i < m->indices.size(); i += 3) {
            const uint32_t a = m->indices[i], b = m->indices[i + 1], c = m->indices[i + 2];
            const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        m->indices = std::move(next);
    }
    for (auto& p : m->positions) p = glm::normalize(p);
    return m;
}

// Closed hexagonal plate (a flake-like prism), diameter 2, thickness 0.3.
std::shared_ptr<TriangleMesh> hex_plate() {
    auto m = std::make_shared<TriangleMesh>();
    for (float y : {-0.15f, 0.15f}) {
        m->positions.push_back({0, y, 0});
        for (int k = 0; k < 6; ++k) {
            const float a = float(k) * 3.14159265f / 3;
            m->positions.push_back({std::cos(a), y, std::sin(a)});
        }
    }
    for (int k = 0; k < 6; ++k) {
        const uint32_t a = 1 + k, b = 1 + (k + 1) % 6;
        m->indices.insert(m->indices.end(), {0, b, a, 7, 7 + a, 7 + b, a, b, 7 + b, a, 7 + b, 7 + a});
    }
    return m;
}

// `count` instances, random rotation, scale 0.05–0.12 m, in a 1.6×1×0.8 m box at the origin.
InstanceSet random_instances(std::vector<std::shared_ptr<TriangleMesh>> protos, size_t count, uint32_t steps,
                             uint64_t seed) {
    InstanceSet is;
    is.name = "flakes";
    is.object_id = 1;
    for (auto& p : protos) is.prototypes.push_back({p, ""});
    is.motion_steps = steps;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    for (size_t i = 0; i < count; ++i) {
        is.prototype_ids.push_back(uint32_t(rng() % protos.size()));
        const glm::vec3 c((u(rng) - 0.5f) * 1.6f, (u(rng) - 0.5f) * 1.0f, (u(rng) - 0.5f) * 0.8f);
        const glm::vec3 axis = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f) + 1e-3f);
        const float angle = 6.2831853f * u(rng), scale = 0.05f + 0.07f * u(rng);
        for (uint32_t s = 0; s < steps; ++s) {
            const glm::vec3 fall(0, -0.02f * float(s), 0);  // 2 cm over the shutter
            glm::mat4 xf = glm::translate(glm::mat4(1), c + fall);
            xf = glm::rotate(xf, angle + 0.3f * float(s), axis);
            is.transforms.push_back(glm::scale(xf, glm::vec3(scale)));
        }
    }
    return is;
}

Scene test_scene(int w, int h) {
    Scene s;
    s.render.width = w;
    s.render.height = h;
    s.camera.position = {0, 0.3, 2.2};
    s.camera.look_at = {0, 0, 0};
    const ParamTable* sun = render::light_params("sun");
    if (!sun) throw std::runtime_error("renderer has no 'sun' light");
    s.lights.push_back({"sun", default_params(*sun)});
    return s;
}

struct Stat { double mean = 0, var_of_mean = 0; };

// Mean of channel `c` over a pixel rectangle and its variance from the film's per-pixel
// variance of the mean (pixels are independent: each sample lands in one pixel).
Stat region(const render::Film& f, int c, int x0, int y0, int x1, int y1) {
    const auto& b = f.layers.at("beauty").data;
    const auto& v = f.layers.at("variance").data;
    Stat s;
    double n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const size_t p = size_t(y) * f.width + x;
            s.mean += b[3 * p + c];
            s.var_of_mean += v[3 * p + c];
            n += 1;
        }
    s.mean /= n;
    s.var_of_mean /= n * n;
    return s;
}

double z_score(const Stat& a, const Stat& b) {
    return (a.mean - b.mean) / std::sqrt(a.var_of_mean + b.var_of_mean);
}

render::Film render(const Scene& s, const FrameGeometry& g, uint64_t seed, int spp) {
    render::FrameJob job;
    job.scene = &s;
    job.geometry = &g;
    job.camera = s.camera;
    job.spp = spp;
    job.seed = seed;
    return render::render_frame(job);
}

// Largest |z| over the whole-image means of R,G,B and the 4×4 regions' means of G.
double max_abs_z(const render::Film& a, const render::Film& b) {
    double worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(z_score(region(a, c, 0, 0, a.width, a.height),
                                                                             region(b, c, 0, 0, b.width, b.height))));
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const int x0 = i * a.width / 4, x1 = (i + 1) * a.width / 4, y0 = j * a.height / 4, y1 = (j + 1) * a.height / 4;
            worst = std::max(worst, std::abs(z_score(region(a, 1, x0, y0, x1, y1), region(b, 1, x0, y0, x1, y1))));
        }
    return worst;
}

// 19 z-tests per comparison: at 4.5 sigma the chance of a false failure is ~1e-4.
constexpr double kZ = 4.5;

TEST(Instancing, InstancedAndFlattenedRendersAgree) {
    const Scene s = test_scene(96, 64);
    FrameGeometry inst;
    inst.instances.push_back(random_instances({icosphere(2), hex_plate()}, 200, 1, 7));
    FrameGeometry flat;
    flat.meshes.push_back(flatten_instances(inst.instances[0], "flakes_flat"));
    ASSERT_EQ(flat.meshes[0].mesh->triangle_count(),
              [&] { size_t n = 0; for (uint32_t p : inst.instances[0].prototype_ids)
                        n += inst.instances[0].prototypes[p].mesh->triangle_count(); return n; }());

    const render::Film a = render(s, inst, 1, 8), b = render(s, flat, 2, 8);
    const Stat ma = region(a, 1, 0, 0, a.width, a.height);
    // The flakes are lit and cover part of the frame: a mean well above its error.
    ASSERT_GT(ma.mean, 10 * std::sqrt(ma.var_of_mean)) << "instanced render is black or pure noise";
    const double z = max_abs_z(a, b);
    std::printf("mean G instanced %.5f ± %.5f, flattened %.5f; max |z| over 19 tests %.2f\n", ma.mean,
                std::sqrt(ma.var_of_mean), region(b, 1, 0, 0, b.width, b.height).mean, z);
    // For looking at: both renders beside the test's scratch files.
    render::write_png(a, std::string(SNOWFX_TEST_TMP) + "/instanced.png", s.render.view, 0);
    render::write_png(b, std::string(SNOWFX_TEST_TMP) + "/flattened.png", s.render.view, 0);
    EXPECT_LT(z, kZ) << "instanced mean " << ma.mean << " vs flattened " << region(b, 1, 0, 0, b.width, b.height).mean;

    // Power of the same test: flattening without the last 20 instances must be detected.
    InstanceSet fewer = inst.instances[0];
    fewer.prototype_ids.resize(180);
    fewer.transforms.resize(180);
    FrameGeometry less;
    less.meshes.push_back(flatten_instances(fewer, "flakes_flat"));
    const render::Film c = render(s, less, 3, 8);
    std::printf("with 10%% of the flakes missing: max |z| %.1f\n", max_abs_z(a, c));
    EXPECT_GT(max_abs_z(a, c), kZ) << "the comparison cannot see 10% of the flakes missing";
}

// Resident set size in bytes (/proc/self/statm, second field, in pages).
size_t resident_bytes() {
    std::ifstream f("/proc/self/statm");
    size_t total = 0, resident = 0;
    f >> total >> resident;
    return resident * size_t(sysconf(_SC_PAGESIZE));
}

// Child mode of the memory test (run in a fresh process so that freed memory
// of an earlier build cannot be reused): builds the instance set plus the
// renderer's scene and writes the growth of the RSS to $INSTANCING_OUT.
TEST(Instancing, DISABLED_MeasureChild) {
    const char* count = std::getenv("INSTANCING_COUNT");
    const char* out = std::getenv("INSTANCING_OUT");
    ASSERT_TRUE(count && out);
    const Scene s = test_scene(16, 16);
    const auto proto = icosphere(4);  // 5120 triangles
    const size_t before = resident_bytes();
    FrameGeometry g;
    g.instances.push_back(random_instances({proto}, std::strtoull(count, nullptr, 10), 2, 11));
    auto fs = render::build_frame_scene(s, g);
    const size_t after = resident_bytes();
    std::ofstream(out) << (double(after) - double(before)) << "\n";
}

double rss_growth(size_t count) {
    const std::string out = std::string(SNOWFX_TEST_TMP) + "/rss_" + std::to_string(count) + ".txt";
    std::remove(out.c_str());
    const std::string env_count = "INSTANCING_COUNT=" + std::to_string(count), env_out = "INSTANCING_OUT=" + out;
    std::vector<std::string> env_s;
    for (char** e = environ; *e; ++e) env_s.push_back(*e);
    env_s.push_back(env_count);
    env_s.push_back(env_out);
    std::vector<char*> envp;
    for (auto& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
    std::string a0 = "/proc/self/exe", a1 = "--gtest_filter=Instancing.DISABLED_MeasureChild",
                a2 = "--gtest_also_run_disabled_tests";
    char* argv[] = {a0.data(), a1.data(), a2.data(), nullptr};
    pid_t pid = 0;
    if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv, envp.data()) != 0)
        throw std::runtime_error("cannot start the measuring child process");
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw std::runtime_error("measuring child for " + std::to_string(count) + " instances failed");
    std::ifstream f(out);
    double bytes = -1;
    if (!(f >> bytes)) throw std::runtime_error(out + ": no measurement written");
    return bytes;
}

// Bound per moving instance: our storage (2 transforms × 64 B + prototype id
// 4 B + the renderer's 12 B hit reference) ≈ 144 B; Embree's instance
// geometry object (~250 B of Geometry state plus its 2 transforms as 2 × 64 B)
// ≈ 400 B; the top-level motion BVH (one leaf reference ~16 B and ~1/4 of a
// 4-wide node with two time steps of bounds, ~2 × 4 × 24 B / 4 ≈ 50 B, plus
// build slack) ≈ 100–200 B. Total ≈ 650–750 B: we assert 2 KiB, still 80×
// below one 5120-triangle copy (≈ 5120 × 40 B ≈ 200 kB) that flattening costs.
constexpr double kMaxBytesPerInstance = 2048;

TEST(Instancing, MemoryGrowsPerInstanceNotPerTriangle) {
    const size_t n = 50000;
    const double d1 = rss_growth(n), d2 = rss_growth(2 * n);
    const double per_instance = (d2 - d1) / double(n);
    std::printf("RSS growth: %zu instances %.1f MB, %zu instances %.1f MB -> %.0f bytes per instance\n", n, d1 / 1e6,
                2 * n, d2 / 1e6, per_instance);
    EXPECT_GT(per_instance, 144) << "less than our own transform storage: the measurement is broken";
    EXPECT_LT(per_instance, kMaxBytesPerInstance);
}

}  // namespace
}  // namespace snowfx
