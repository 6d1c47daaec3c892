// Memory bounded before it is allocated (issue 27): each oversized input is
// refused with exit 3, a message naming the JSON path (or file), the
// estimate and the limit, quickly and with a small peak RSS (printed as a
// [figure] line; the issue's audit saw 4.8-48 GB allocations, OOM kills and
// "Embree error 4" for these).
#include "harness.h"

using namespace reliability;

namespace {

// Far below what any of these would allocate (GBs), far above an idle snowfx (~130 MiB).
double rss_ceiling_mib() { return SNOWFX_SANITIZED ? 1200 : 400; }

void expect_refused(const std::string& what, const Result& r, const std::string& json_path,
                    const std::string& limit_text = "above the memory limit of") {
    SCOPED_TRACE(what);
    report("refused " + what, r);
    EXPECT_EQ(r.code, 3) << r.describe();
    EXPECT_TRUE(contains(r.err, json_path)) << r.err;
    EXPECT_TRUE(contains(r.err, "would need an estimated")) << r.err;
    EXPECT_TRUE(contains(r.err, limit_text)) << r.err;
    EXPECT_LT(r.rss_mb, rss_ceiling_mib()) << "allocated before refusing";
    EXPECT_LT(r.seconds, 20.0);
}

std::string generator(const std::string& name, const std::string& params) {
    return R"("generators": [{"generator": ")" + name + R"(", "params": {)" + params + "}}]";
}

}  // namespace

TEST(MemoryBounds, AHugeFilmIsRefusedBeforeAllocating) {
    const std::string scene = write_scene(scratch("huge_film"));
    const Result r = snowfx({"render", scene, "-D", "render/width=65536", "-D", "render/height=65536", "--progress", "none"});
    expect_refused("65536x65536 film", r, "scene.json: /render/width: a 65536x65536 frame");
    EXPECT_FALSE(fs::exists(fs::path(scene).parent_path() / "out.exr"));
}

TEST(MemoryBounds, TheLimitComesFromTheCommandLineOrTheScene) {
    const std::string scene = write_scene(scratch("limit_sources"));
    // 4096^2 is fine by default; not under 1 GB, whether the limit comes from the command line or the scene.
    const std::vector<std::string> big = {"render", scene, "-D", "render/width=4096", "-D", "render/height=4096"};
    std::vector<std::string> cli = big;
    cli.insert(cli.end(), {"--memory-limit", "1", "--progress", "none"});
    expect_refused("4096^2 film at --memory-limit 1", snowfx(cli), "/render/width", "above the memory limit of 1.0 GB");
    std::vector<std::string> in_scene = big;
    in_scene.insert(in_scene.end(), {"-D", "render/memory_limit_gb=1", "--progress", "none"});
    expect_refused("4096^2 film at render/memory_limit_gb 1", snowfx(in_scene), "/render/width",
                   "above the memory limit of 1.0 GB");
    const Result usage = snowfx({"render", scene, "--memory-limit", "lots"});
    EXPECT_EQ(usage.code, 2) << usage.describe();
}

TEST(MemoryBounds, PrimitivesAtTheirLargestSegmentCountsAreRefused) {
    const std::string dir = scratch("huge_primitives");
    for (const auto& [what, object, path] : std::vector<std::tuple<std::string, std::string, std::string>>{
             {"terrain resolution 8192", R"({"type": "terrain", "name": "t", "material": "ground", "resolution": 8192})",
              "/objects/0/resolution"},
             {"sphere 4096x4096", R"({"type": "sphere", "name": "s", "material": "ground", "segments": 4096, "rings": 4096})",
              "/objects/0/segments"},
             {"plane 4096 segments", R"({"type": "plane", "name": "p", "material": "ground", "segments": 4096})",
              "/objects/0/segments"}}) {
        const std::string scene = write_scene(dir, "", object);
        // 2 GB: below what each needs (6.9 GB for the terrain), so the test means the same on any machine.
        expect_refused(what, snowfx({"render", scene, "--memory-limit", "2", "--progress", "none"}), path);
    }
}

TEST(MemoryBounds, AHugeSceneFileIsRefusedBeforeParsing) {
    const std::string dir = scratch("huge_scene");
    std::string text = scene_text();
    text.insert(text.find("\"render\""), "\"description\": \"" + std::string(size_t(20) << 20, 'x') + "\",\n  ");
    write_text(dir + "/big.json", text);
    expect_refused("20 MB scene at --memory-limit 0.2",
                   snowfx({"generate", dir + "/big.json", "--export", dir + "/x.ply", "--memory-limit", "0.2"}),
                   "big.json: parsing this");
}

TEST(MemoryBounds, GeneratorParametersAreRefusedBeforeAllocating) {
    const std::string dir = scratch("huge_generators");
    const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
        {"snowfall count 1e9", generator("snowfall", R"("count": 1000000000, "flake_count": 1, "radius": 20)"),
         "/generators/0/params/count"},
        {"snowfall rate 1e9", generator("snowfall", R"("mode": "rate", "rate": 1e9, "flake_count": 1, "radius": 20)"),
         "/generators/0/params/rate"},
        {"accumulation resolution 16384", generator("accumulation", R"("resolution": 16384, "pool": 1000)"),
         "/generators/0/params/resolution"},
        {"accumulation pool 2e9", generator("accumulation", R"("resolution": 64, "pool": 2000000000)"),
         "/generators/0/params/pool"},
        {"mold points 1e9", generator("mold", R"("points": 1000000000, "voxel_size": 0.05, "rays": 4, "sample_spacing": 0.2)"),
         "/generators/0/params/points"},
        {"cover sample_spacing 1e-9, max_samples 1e9",
         generator("cover", R"("sample_spacing": 1e-9, "max_samples": 1000000000, "rays": 4)"),
         "/generators/0/params/max_samples"},
    };
    for (const auto& [what, gen, path] : cases) {
        const std::string scene = write_scene(dir, gen);
        expect_refused(what, snowfx({"generate", scene, "--export", dir + "/x.ply"}, within(60)), path);
    }
}

// The merged export copies every instanced prototype: estimated first.
TEST(MemoryBounds, AnExportOfManyInstancesIsRefusedBeforeMerging) {
    const std::string dir = scratch("huge_export");
    const std::string scene = write_scene(dir, generator("snowfall", R"("count": 2000000, "flake_count": 1, "radius": 20)"));
    const Result r = snowfx({"generate", scene, "--export", dir + "/x.ply", "--memory-limit", "3"}, within(120));
    report("refused export of 2e6 instanced flakes", r);
    EXPECT_EQ(r.code, 3) << r.describe();
    EXPECT_TRUE(contains(r.err, "/generators: exporting")) << r.err;
    EXPECT_LT(r.rss_mb, 3000) << "the merge ran";
}
