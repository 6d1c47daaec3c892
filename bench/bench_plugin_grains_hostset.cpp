// Host level set size (issue 9, item 3): scenes/grains_dragon.json's host,
// the 10x dragon (dragon_vrip_res3) and the scene's 14 m x 14 m ground
// plane (every visible object is an occluder), as an OpenVDB narrow band.
//
// full: both meshes as the generator used to pass them; clipped: the ground
// cut to the columns over the dragon's box widened by the generator's
// margin (grains_generator.cpp gather_host, host_clip.h). Prints build time
// and peak RSS; run once per mode (peak RSS is per process).
#include "grains/host_clip.h"
#include "grains/host_collision.h"
#include "scan_input.h"

#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace snowfx::plugin::grains;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_plugin_grains_hostset", Kind::speed,
                 "Build time and peak memory of the grains' host level set (the 10x dragon and a 14 m ground) with the ground full or clipped.",
                 {{"voxel", "0.0025", "voxel size, m"},
                  {"ground", "clipped", "full or clipped (run once per mode: peak RSS is per process)"}});

int run(Run& b) {
    const float voxel = float(b.number("voxel"));
    if (!(voxel > 0)) throw Error("option voxel: expected > 0");
    if (b.text("ground") != "full" && b.text("ground") != "clipped") throw Error("option ground: expected full or clipped");
    const bool clipped = b.text("ground") == "clipped";
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    std::vector<glm::vec3> dragon;
    std::vector<uint32_t> dragon_idx;
    const std::string ply = std::string(SNOWFX_ASSETS_DIR) + "/stanford-dragon/dragon_vrip_res3.ply";
    b.input(ply, "run scripts/fetch-assets.sh");
    if (!read_scan(ply, dragon, dragon_idx)) throw Error("cannot read " + ply);
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (auto& p : dragon) {
        p = p * 10.0f + glm::vec3(0.06f, -0.52f, 0.04f);  // the scene's transform
        lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    const std::vector<glm::vec3> ground{{-7, 0, -7}, {7, 0, -7}, {7, 0, 7}, {-7, 0, 7}};
    const std::vector<uint32_t> ground_idx{0, 2, 1, 0, 3, 2};
    std::vector<glm::vec3> pos = dragon;
    std::vector<uint32_t> idx = dragon_idx;
    const float radius = 2 * voxel;  // the generator's default voxel: half the grain radius
    if (clipped) {
        const float margin = std::max(0.1f * std::max(hi.x - lo.x, hi.z - lo.z), 20 * radius);
        clip_to_columns(ground, ground_idx, {lo.x - margin, lo.z - margin}, {hi.x + margin, hi.z + margin}, pos, idx);
    } else {
        const uint32_t base = uint32_t(pos.size());
        pos.insert(pos.end(), ground.begin(), ground.end());
        for (uint32_t i : ground_idx) idx.push_back(base + i);
    }
    const float band_voxels = std::max(3.0f, std::ceil(2.5f * radius / voxel) + 1);
    auto t0 = Clock::now();
    LevelSetSdf host(pos, idx, voxel, band_voxels);
    const double build_s = seconds_since(t0);
    glm::vec3 blo, bhi;
    host.bounds(blo, bhi);
    std::printf("host level set (%s ground), voxel %.2f mm, band %.0f voxels: %.1f s, peak RSS %.0f MB; "
                "active box %.2f x %.2f x %.2f m\n",
                clipped ? "clipped" : "full", voxel * 1e3, band_voxels, build_s, peak_rss_mb(), bhi.x - blo.x,
                bhi.y - blo.y, bhi.z - blo.z);
    b.figure("level set build", build_s, "s");
    b.figure("peak RSS", peak_rss_mb(), "MB");
    return 0;
}
