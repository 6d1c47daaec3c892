// Instancing in the renderer (issue 8): instanced and flattened renders of
// the same flakes agree statistically, and the scene's memory grows per
// instance, not per prototype triangle.
#include "instancing_fixtures.h"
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

using namespace instancing_test;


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

    const render::Film a = render_film(s, inst, 1, 8), b = render_film(s, flat, 2, 8);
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
    const render::Film c = render_film(s, less, 3, 8);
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
