// Packet potential of the coherent first bounce in bench_render's scene
// (dragon + ground, 1280×720): camera rays traced as rtcIntersect1 singles
// versus rtcIntersect8 (4×2 pixel blocks) / rtcIntersect16 (4×4 blocks) /
// rtcIntersect1M (one 16×16 tile) with RTC_INTERSECT_CONTEXT_FLAG_COHERENT,
// and the first hits' sun shadow rays as rtcOccluded1 versus rtcOccluded16.
// One thread, the same rays in the same block order for every variant; each
// variant is timed over `passes` jittered passes (best of 3 repetitions).
// Measured (1 thread, loaded 2-core machine, 15:00 UTC 2026-12-13): singles
// 12.0 Mrays/s, rtcIntersect8 25.2, rtcIntersect16 31.6 (x2.6), rtcIntersect1M
// 28.4; sun shadow rays rtcOccluded1 10.3, rtcOccluded16 17.8 (x1.7). Hits of
// packets and singles agree (hit distances bit for bit on all 3.7 M rays).
// Usage: bench_render_packets [--passes N]
#include "bench_render_scene.h"
#include "harness/harness.h"
#include "render/camera/camera.h"
#include "render/geometry/embree_scene.h"
#include "render/lights/light.h"

#include <embree3/rtcore.h>

#include <xmmintrin.h>
#include <pmmintrin.h>

#include <algorithm>
#include <random>

using namespace snowfx;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_render_packets", Kind::speed,
                 "Packet potential of the coherent first bounce: camera and sun shadow rays as singles against 8/16-ray packets and streams.",
                 {{"passes", "4", "jittered passes over the image per variant"}});

namespace {

constexpr int kW = 1280, kH = 720;

// Rays in 4×4 pixel-block order (16 consecutive rays = one block; blocks in
// 16×16 tiles, as the renderer walks them).
std::vector<render::Ray> camera_rays(const render::Camera& cam, int passes) {
    std::vector<render::Ray> rays;
    rays.reserve(size_t(kW) * kH * passes);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    for (int pass = 0; pass < passes; ++pass)
        for (int ty = 0; ty < kH; ty += 16)
            for (int tx = 0; tx < kW; tx += 16)
                for (int by = ty; by < ty + 16; by += 4)
                    for (int bx = tx; bx < tx + 16; bx += 4)
                        for (int y = by; y < by + 4; ++y)
                            for (int x = bx; x < bx + 4; ++x)
                                rays.push_back(cam.generate(glm::vec2(x + u01(rng), y + u01(rng)), {0.5f, 0.5f}, 0));
    return rays;
}

void fill1(RTCRayHit& rh, const render::Ray& r) {
    rh.ray.org_x = r.o.x; rh.ray.org_y = r.o.y; rh.ray.org_z = r.o.z;
    rh.ray.dir_x = r.d.x; rh.ray.dir_y = r.d.y; rh.ray.dir_z = r.d.z;
    rh.ray.tnear = 0; rh.ray.tfar = r.tmax; rh.ray.time = r.time;
    rh.ray.mask = ~0u; rh.ray.id = 0; rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

template <int K, class RayHitK>
void fillK(RayHitK& rh, const render::Ray* r) {
    for (int i = 0; i < K; ++i) {
        rh.ray.org_x[i] = r[i].o.x; rh.ray.org_y[i] = r[i].o.y; rh.ray.org_z[i] = r[i].o.z;
        rh.ray.dir_x[i] = r[i].d.x; rh.ray.dir_y[i] = r[i].d.y; rh.ray.dir_z[i] = r[i].d.z;
        rh.ray.tnear[i] = 0; rh.ray.tfar[i] = r[i].tmax; rh.ray.time[i] = r[i].time;
        rh.ray.mask[i] = ~0u; rh.ray.id[i] = 0; rh.ray.flags[i] = 0;
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
}

template <class F>
double best_of_3(F&& f) {
    double best = 1e30;
    for (int k = 0; k < 3; ++k) {
        const auto t0 = Clock::now();
        f();
        best = std::min(best, seconds_since(t0));
    }
    return best;
}

}  // namespace

int run(Run& opt) {
    const int passes = int(opt.integer("passes"));
    if (passes < 1) throw Error("option passes: expected >= 1");
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    auto dragon = load_dragon();
    Bench b;
    setup(b, dragon, kW, kH);
    sun_and_sky(b.scene);
    render::RenderGeometry rg(b.geo, [](const std::string&, const std::string&) { return 0; }, [](int) { return false; });
    const RTCScene scene = rg.scene();
    const render::Camera cam(b.scene.camera, kW, kH);
    const std::vector<render::Ray> rays = camera_rays(cam, passes);
    const size_t n = rays.size();
    std::printf("%zu camera rays (%d passes of %dx%d)\n", n, passes, kW, kH);

    RTCIntersectContext incoherent, coherent;
    rtcInitIntersectContext(&incoherent);
    rtcInitIntersectContext(&coherent);
    coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;

    std::vector<float> tfar1(n);
    const double t1 = best_of_3([&] {
        for (size_t i = 0; i < n; ++i) {
            RTCRayHit rh;
            fill1(rh, rays[i]);
            rtcIntersect1(scene, &incoherent, &rh);
            tfar1[i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -1.0f : rh.ray.tfar;
        }
    });
    alignas(64) const int valid16[16] = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
    size_t mismatches = 0;
    const double t8 = best_of_3([&] {
        for (size_t i = 0; i + 8 <= n; i += 8) {
            RTCRayHit8 rh;
            fillK<8>(rh, &rays[i]);
            rtcIntersect8(valid16, scene, &coherent, &rh);
        }
    });
    const double t16 = best_of_3([&] {
        for (size_t i = 0; i + 16 <= n; i += 16) {
            RTCRayHit16 rh;
            fillK<16>(rh, &rays[i]);
            rtcIntersect16(valid16, scene, &coherent, &rh);
            for (int k = 0; k < 16; ++k) {
                const float t = rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? -1.0f : rh.ray.tfar[k];
                mismatches += t != tfar1[i + k];
            }
        }
    });
    const double t1m = best_of_3([&] {
        std::vector<RTCRayHit> tile(256);
        for (size_t i = 0; i < n; i += 256) {
            const size_t m = std::min<size_t>(256, n - i);
            for (size_t k = 0; k < m; ++k) fill1(tile[k], rays[i + k]);
            rtcIntersect1M(scene, &coherent, tile.data(), unsigned(m), sizeof(RTCRayHit));
        }
    });
    auto line = [&](const char* what, double t, double base) {
        std::printf("  %-34s %7.2f Mrays/s  %6.1f ns/ray  x%.2f\n", what, n / t / 1e6, t / n * 1e9, base / t);
    };
    std::printf("camera rays (closest hit):\n");
    line("rtcIntersect1", t1, t1);
    line("rtcIntersect8  4x2 coherent", t8, t1);
    line("rtcIntersect16 4x4 coherent", t16, t1);
    line("rtcIntersect1M 16x16 coherent", t1m, t1);
    opt.figure("camera rays, rtcIntersect1", t1 / double(n) * 1e9, "ns/ray");
    opt.ratio("camera rays, rtcIntersect16 4x4 speed-up", t1, t16);
    std::printf("  packet/single hit distance mismatches: %zu of %zu\n", mismatches, n);

    // Sun shadow rays from the first hits (misses: inactive lanes).
    const glm::vec3 sun = render::sun_direction(b.scene.lights[0].params);
    std::vector<render::Ray> shadow(n);
    std::vector<int> valid(n, 0);
    size_t n_shadow = 0;
    for (size_t i = 0; i < n; ++i) {
        render::SurfaceHit h;
        if (!rg.intersect(rays[i], &h)) continue;
        shadow[i] = render::spawn_ray(h, sun);
        valid[i] = -1;
        ++n_shadow;
    }
    size_t occluded1 = 0, occluded16 = 0;
    const double s1 = best_of_3([&] {
        occluded1 = 0;
        for (size_t i = 0; i < n; ++i) {
            if (!valid[i]) continue;
            RTCRayHit rh;
            fill1(rh, shadow[i]);
            rtcOccluded1(scene, &incoherent, &rh.ray);
            occluded1 += rh.ray.tfar < 0;
        }
    });
    const double s16 = best_of_3([&] {
        occluded16 = 0;
        for (size_t i = 0; i + 16 <= n; i += 16) {
            RTCRayHit16 rh;
            fillK<16>(rh, &shadow[i]);
            alignas(64) int v[16];  // Embree reads the mask with aligned loads
            std::copy_n(&valid[i], 16, v);
            rtcOccluded16(v, scene, &coherent, &rh.ray);
            for (int k = 0; k < 16; ++k) occluded16 += valid[i + k] && rh.ray.tfar[k] < 0;
        }
    });
    std::printf("sun shadow rays from first hits (%zu, %zu occluded / %zu by packets):\n", n_shadow, occluded1, occluded16);
    std::printf("  %-34s %7.2f Mrays/s  %6.1f ns/ray\n", "rtcOccluded1", n_shadow / s1 / 1e6, s1 / n_shadow * 1e9);
    std::printf("  %-34s %7.2f Mrays/s  %6.1f ns/ray  x%.2f\n", "rtcOccluded16 4x4 coherent", n_shadow / s16 / 1e6,
                s16 / n_shadow * 1e9, s1 / s16);
    opt.ratio("sun shadow rays, rtcOccluded16 4x4 speed-up", s1, s16);
    return 0;
}
