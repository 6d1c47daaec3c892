// The generator output cache: exact round trip, hit, miss on a parameter
// change (with the real plugin's output_hash), damaged entries are misses
// with a warning, files written through temp + rename.
#include "cache/generator_cache.h"

#include <snowfx/plugin.h>

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <cstring>

namespace fs = std::filesystem;
using namespace snowfx;
using namespace snowfx::cache;

namespace {

std::string fresh_dir(const std::string& name) {
    const fs::path d = fs::path(SNOWFX_TEST_TMP) / name;
    fs::remove_all(d);
    return d.string();
}

CachedOutput sample_output() {
    auto mesh = std::make_shared<TriangleMesh>();
    mesh->name = "snow_cover";
    mesh->positions = {{0, 0, 0}, {1, 0, 0}, {0, 0.1f, 1}, {1, 0.2f, 1}};
    mesh->normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
    mesh->uvs = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    mesh->indices = {0, 1, 2, 2, 1, 3};
    mesh->attributes.push_back({"snow_depth", 1, {0.1f, 0.2f, 0.3f, 0.4f}});
    auto flake = std::make_shared<TriangleMesh>();
    flake->name = "flake";
    flake->positions = {{0, 0, 0}, {0.001f, 0, 0}, {0, 0.001f, 0}};
    flake->indices = {0, 1, 2};

    CachedOutput out;
    MeshObject a;
    a.name = "cover_a";
    a.mesh = mesh;
    a.material = "snow";
    a.object_id = 7;
    a.placement.xf[3] = glm::vec4(1, 2, 3, 1);
    MeshObject b = a;  // shares the mesh
    b.name = "cover_b";
    b.visible = false;
    b.placement.motion = {glm::mat4(1.0f), glm::mat4(2.0f)};
    out.geometry.meshes = {a, b};
    SphereSet s;
    s.name = "grains";
    s.xyzr = {{0, 1, 2, 0.001f}, {3, 4, 5, 0.002f}};
    s.material = "ice";
    s.object_id = 9;
    out.geometry.spheres = {s};
    InstanceSet in;
    in.name = "flakes";
    in.prototypes = {{flake, "ice"}, {mesh, "snow"}};
    in.prototype_ids = {0, 1, 0};
    in.motion_steps = 2;
    in.transforms.assign(6, glm::mat4(1.0f));
    in.transforms[5][3] = glm::vec4(0, -1, 0, 1);
    in.object_id = 10;
    out.geometry.instances = {in};
    out.mesh_sources = {3, -1};
    out.stats = {{"triangles", 2}, {"seconds", 0.25}};
    return out;
}

void expect_equal(const CachedOutput& x, const CachedOutput& y) {
    ASSERT_EQ(x.geometry.meshes.size(), y.geometry.meshes.size());
    for (size_t i = 0; i < x.geometry.meshes.size(); ++i) {
        const auto &a = x.geometry.meshes[i], &b = y.geometry.meshes[i];
        EXPECT_EQ(a.name, b.name);
        EXPECT_EQ(a.material, b.material);
        EXPECT_EQ(a.object_id, b.object_id);
        EXPECT_EQ(a.visible, b.visible);
        EXPECT_EQ(a.placement.xf, b.placement.xf);
        EXPECT_EQ(a.placement.motion, b.placement.motion);
        EXPECT_EQ(a.mesh->positions, b.mesh->positions);
        EXPECT_EQ(a.mesh->normals, b.mesh->normals);
        EXPECT_EQ(a.mesh->uvs, b.mesh->uvs);
        EXPECT_EQ(a.mesh->indices, b.mesh->indices);
        ASSERT_EQ(a.mesh->attributes.size(), b.mesh->attributes.size());
        EXPECT_EQ(a.mesh->attributes[0].data, b.mesh->attributes[0].data);
    }
    ASSERT_EQ(y.geometry.spheres.size(), 1u);
    EXPECT_EQ(x.geometry.spheres[0].xyzr, y.geometry.spheres[0].xyzr);
    ASSERT_EQ(y.geometry.instances.size(), 1u);
    EXPECT_EQ(x.geometry.instances[0].transforms, y.geometry.instances[0].transforms);
    EXPECT_EQ(x.geometry.instances[0].prototype_ids, y.geometry.instances[0].prototype_ids);
    EXPECT_EQ(x.geometry.instances[0].motion_steps, y.geometry.instances[0].motion_steps);
    EXPECT_EQ(x.geometry.instances[0].prototypes[0].mesh->positions, y.geometry.instances[0].prototypes[0].mesh->positions);
    EXPECT_EQ(x.mesh_sources, y.mesh_sources);
    EXPECT_EQ(x.stats, y.stats);
}

}  // namespace

TEST(Cache, SerializeRoundTripIsExactAndKeepsSharing) {
    const CachedOutput out = sample_output();
    const CachedOutput back = deserialize(serialize(out));
    expect_equal(out, back);
    EXPECT_EQ(back.geometry.meshes[0].mesh.get(), back.geometry.meshes[1].mesh.get());
    EXPECT_EQ(back.geometry.meshes[0].mesh.get(), back.geometry.instances[0].prototypes[1].mesh.get());
}

TEST(Cache, StoreThenLoadHits) {
    std::vector<std::string> warnings;
    GeneratorCache c(fresh_dir("hit"), [&](const std::string& w) { warnings.push_back(w); });
    EXPECT_FALSE(c.load(42, "snow 0.1.0").has_value());  // empty cache: miss, no warning
    ASSERT_TRUE(c.store(42, "snow 0.1.0", sample_output()));
    auto got = c.load(42, "snow 0.1.0");
    ASSERT_TRUE(got.has_value());
    expect_equal(sample_output(), *got);
    EXPECT_TRUE(warnings.empty());
    // Only the entry itself is left: the temporary file was renamed.
    int files = 0;
    for (auto& e : fs::directory_iterator(c.dir())) {
        ++files;
        EXPECT_EQ(e.path().extension(), ".sfxgeo") << e.path();
    }
    EXPECT_EQ(files, 1);
}

TEST(Cache, OtherHashOrSaltMisses) {
    GeneratorCache c(fresh_dir("salt"));
    ASSERT_TRUE(c.store(42, "snow 0.1.0", sample_output()));
    EXPECT_FALSE(c.load(43, "snow 0.1.0").has_value());
    EXPECT_FALSE(c.load(42, "snow 0.2.0").has_value()) << "a new plugin version must not reuse old snow";
}

namespace {

// Damages the single entry of `c` with `edit`, then expects a miss and one
// warning naming the file.
void expect_damaged_entry_misses(const std::string& name, const std::function<void(const std::string&)>& edit,
                                 const std::string& reason) {
    std::vector<std::string> warnings;
    GeneratorCache c(fresh_dir(name), [&](const std::string& w) { warnings.push_back(w); });
    ASSERT_TRUE(c.store(7, "s", sample_output()));
    const std::string path = c.path_of(c.key(7, "s"));
    edit(path);
    EXPECT_FALSE(c.load(7, "s").has_value()) << name;
    ASSERT_EQ(warnings.size(), 1u) << name;
    EXPECT_NE(warnings[0].find(path), std::string::npos) << warnings[0];
    EXPECT_NE(warnings[0].find(reason), std::string::npos) << warnings[0];
    // Storing again repairs it.
    ASSERT_TRUE(c.store(7, "s", sample_output()));
    EXPECT_TRUE(c.load(7, "s").has_value());
}

void flip_byte(const std::string& path, std::streamoff at) {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(at);
    char ch = 0;
    f.read(&ch, 1);
    ch ^= 0x5a;
    f.seekp(at);
    f.write(&ch, 1);
}

}  // namespace

TEST(Cache, CorruptPayloadIsAMissWithWarning) {
    expect_damaged_entry_misses("corrupt", [](const std::string& p) { flip_byte(p, 100); }, "checksum");
}

TEST(Cache, TruncatedFileIsAMiss) {
    expect_damaged_entry_misses(
        "truncated", [](const std::string& p) { fs::resize_file(p, fs::file_size(p) - 10); }, "truncated");
    expect_damaged_entry_misses("header", [](const std::string& p) { fs::resize_file(p, 20); }, "header");
}

TEST(Cache, OtherFormatVersionIsAMiss) {
    expect_damaged_entry_misses("version", [](const std::string& p) { flip_byte(p, 8); }, "format version");
}

TEST(Cache, GarbageFileIsAMiss) {
    expect_damaged_entry_misses(
        "garbage", [](const std::string& p) { std::ofstream(p, std::ios::trunc) << "hello"; }, "header");
}

TEST(Cache, MalformedPayloadRejectedWithoutHugeAllocation) {
    std::string payload = serialize(sample_output());
    // Claim 2^60 meshes in the table: must be an error, not an allocation.
    uint64_t huge = 1ull << 60;
    std::memcpy(payload.data(), &huge, sizeof huge);
    EXPECT_THROW(deserialize(payload), std::runtime_error);
    EXPECT_THROW(deserialize(payload.substr(0, payload.size() - 1)), std::runtime_error);
    EXPECT_THROW(deserialize(serialize(sample_output()) + "x"), std::runtime_error);
}

TEST(Cache, DefaultDirBesideOutputOrFromEnvironment) {
    ::unsetenv("SNOWFX_CACHE");
    EXPECT_EQ(GeneratorCache::default_dir("out/shot_####.exr"), "out/.snowfx-cache");
    EXPECT_EQ(GeneratorCache::default_dir("frame.exr"), ".snowfx-cache");
    ::setenv("SNOWFX_CACHE", "/scratch/cache", 1);
    EXPECT_EQ(GeneratorCache::default_dir("out/x.exr"), "/scratch/cache");
    ::setenv("SNOWFX_CACHE", "off", 1);
    EXPECT_EQ(GeneratorCache::default_dir("out/x.exr"), "");
    ::unsetenv("SNOWFX_CACHE");
    GeneratorCache off("");
    EXPECT_FALSE(off.enabled());
    EXPECT_FALSE(off.store(1, "", sample_output()));
    EXPECT_FALSE(off.load(1, "").has_value());
}

TEST(Cache, UnwritableFolderWarnsAndDoesNotThrow) {
    const std::string file = std::string(SNOWFX_TEST_TMP) + "/not_a_dir";
    std::ofstream(file) << "x";
    std::vector<std::string> warnings;
    GeneratorCache c(file + "/sub", [&](const std::string& w) { warnings.push_back(w); });
    EXPECT_FALSE(c.store(1, "", sample_output()));
    EXPECT_EQ(warnings.size(), 1u);
}

// A parameter change gives the generator another output_hash, hence a miss:
// checked with the real plugin's hash of its first static generator.
TEST(Cache, ParameterChangeMissesWithThePluginsHash) {
    void* so = dlopen(SNOWFX_PLUGIN_PATH, RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(so, nullptr) << "plugin not built: " << SNOWFX_PLUGIN_PATH << ": " << dlerror();
    auto entry = reinterpret_cast<decltype(&snowfx_plugin_entry)>(dlsym(so, "snowfx_plugin_entry"));
    ASSERT_NE(entry, nullptr);
    const snowfx_plugin_api* api = nullptr;
    ASSERT_EQ(entry(SNOWFX_ABI_VERSION_MAJOR, SNOWFX_ABI_VERSION_MINOR, &api, nullptr), SNOWFX_OK);
    const snowfx_generator_desc* gen = nullptr;
    const snowfx_param_desc* num = nullptr;
    for (uint32_t i = 0; i < api->generator_count && !num; ++i) {
        const snowfx_generator_desc* g = api->generator(i);
        if (g->flags & SNOWFX_GENERATOR_ANIMATED) continue;
        for (uint32_t p = 0; p < g->param_count; ++p)
            if (g->params[p].type == SNOWFX_PARAM_FLOAT && g->params[p].max_value > g->params[p].default_number[0]) {
                gen = g;
                num = &g->params[p];
                break;
            }
    }
    ASSERT_NE(num, nullptr) << "the plugin has no static generator with a float parameter";

    // One target: a unit quad.
    const float pos[] = {0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 1};
    const uint32_t idx[] = {0, 1, 2, 2, 1, 3};
    snowfx_mesh_in mesh{};
    mesh.struct_size = sizeof mesh;
    mesh.name = "ground";
    mesh.object_id = 1;
    mesh.flags = SNOWFX_MESH_TARGET;
    const float xf[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    std::copy(xf, xf + 12, mesh.transform);
    mesh.vertex_count = 4;
    mesh.positions = pos;
    mesh.triangle_count = 2;
    mesh.indices = idx;
    auto hash_with = [&](double value) {
        snowfx_param_value v{};
        v.struct_size = sizeof v;
        v.name = num->name;
        v.type = SNOWFX_PARAM_FLOAT;
        v.number[0] = value;
        snowfx_generate_input in{};
        in.struct_size = sizeof in;
        in.mesh_count = 1;
        in.meshes = &mesh;
        in.param_count = 1;
        in.params = &v;
        in.seed = 1;
        in.frame = 1;
        in.fps = 24;
        uint64_t h = 0;
        EXPECT_EQ(api->output_hash(gen->id, &in, &h), SNOWFX_OK) << api->last_error();
        return h;
    };
    const double d = num->default_number[0];
    const double changed = std::min(num->max_value, d + std::max(1e-3, std::fabs(d) * 0.1));
    const uint64_t h0 = hash_with(d), h0_again = hash_with(d), h1 = hash_with(changed);
    EXPECT_EQ(h0, h0_again);
    EXPECT_NE(h0, h1) << gen->id << "." << num->name;

    GeneratorCache c(fresh_dir("plugin_hash"));
    const std::string salt = std::string(api->plugin_name) + " " + api->plugin_version;
    ASSERT_TRUE(c.store(h0, salt, sample_output()));
    EXPECT_TRUE(c.load(h0, salt).has_value());
    EXPECT_FALSE(c.load(h1, salt).has_value()) << "changing " << num->name << " must miss";
    dlclose(so);
}
