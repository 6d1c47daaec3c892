// The plugin's OpenVDB generators (mold, grains) live in a second library,
// snowfx_snow_vdb.so, opened on their first run (plugin/vdb_library.h):
// loading the plugin and running any other generator never loads OpenVDB,
// the vdb generators behave as if they were in the plugin (status codes,
// messages), and a missing library is a one-line error naming it.
#include "plugin_fixture.h"

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace snowfx::test;
namespace fs = std::filesystem;

namespace {

bool openvdb_mapped() {
    std::ifstream maps("/proc/self/maps");
    std::stringstream s;
    s << maps.rdbuf();
    return s.str().find("libopenvdb") != std::string::npos;
}

struct Outcome {
    snowfx_status status = SNOWFX_OK;
    std::string error;
    uint32_t triangles = 0, images = 0;
};

Outcome run(const snowfx_plugin_api* api, const char* id, const Input& input) {
    Outcome r;
    snowfx_result* res = nullptr;
    r.status = api->generate(id, &input.in, &res);
    if (r.status != SNOWFX_OK) {
        r.error = api->last_error();
        return r;
    }
    const snowfx_output* out = api->result_output(res);
    for (uint32_t m = 0; m < out->mesh_count; ++m) r.triangles += out->meshes[m].triangle_count;
    r.images = out->image_count;
    api->release(res);
    return r;
}

const snowfx_plugin_api* load(const std::string& path) {
    void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept open, as LoadedPlugin does
    if (!lib) throw std::runtime_error("dlopen " + path + ": " + dlerror());
    auto entry = reinterpret_cast<snowfx_plugin_entry_fn>(dlsym(lib, SNOWFX_PLUGIN_ENTRY_NAME));
    if (!entry) throw std::runtime_error(path + ": no entry point");
    const snowfx_plugin_api* api = nullptr;
    if (entry(SNOWFX_ABI_VERSION_MAJOR, SNOWFX_ABI_VERSION_MINOR, &api, nullptr) != SNOWFX_OK)
        throw std::runtime_error(path + ": entry refused");
    return api;
}

bool has_generator(const snowfx_plugin_api* api, const std::string& id) {
    for (uint32_t i = 0; i < api->generator_count; ++i)
        if (api->generator(i)->id == id) return true;
    return false;
}

}  // namespace

TEST(PluginVdbLibrary, OnlyTheVdbGeneratorsLoadOpenVdbAndTheyKeepTheirErrors) {
    // ctest runs each test in its own process; run alone, nothing else here loads OpenVDB either.
    ASSERT_FALSE(openvdb_mapped()) << "OpenVDB was loaded before the plugin: run this test in its own process";
    const snowfx_plugin_api* api = load(SNOWFX_PLUGIN_PATH);
    EXPECT_TRUE(has_generator(api, "mold") && has_generator(api, "grains") && has_generator(api, "flakes"));
    EXPECT_FALSE(openvdb_mapped()) << "loading the plugin loaded OpenVDB";

    Input flake({}, {number_param("radius", SNOWFX_PARAM_INT, 20), number_param("image_size", SNOWFX_PARAM_INT, 32)});
    const Outcome f = run(api, "flakes", flake);
    ASSERT_EQ(f.status, SNOWFX_OK) << f.error;
    EXPECT_EQ(f.images, 1u);
    Mesh plane = grid_plane(1, 2);
    std::vector<snowfx_mesh_in> meshes = {plane.view()};
    Input cover(meshes, {number_param("sample_spacing", SNOWFX_PARAM_FLOAT, 0.1), number_param("rays", SNOWFX_PARAM_INT, 4)});
    const Outcome c = run(api, "cover", cover);
    ASSERT_EQ(c.status, SNOWFX_OK) << c.error;
    EXPECT_FALSE(openvdb_mapped()) << "a flake or a cover loaded OpenVDB";

    // An error raised inside the vdb library (the mold's memory estimate) keeps its status and message.
    Input fine(meshes, {number_param("sample_spacing", SNOWFX_PARAM_FLOAT, 0.1), number_param("rays", SNOWFX_PARAM_INT, 4),
                        number_param("voxel_size", SNOWFX_PARAM_FLOAT, 2e-5)});
    const Outcome bad = run(api, "mold", fine);
    EXPECT_EQ(bad.status, SNOWFX_ERROR_INVALID_ARGUMENT) << bad.error;
    EXPECT_EQ(bad.error.rfind("mold: voxel_size: ", 0), 0u) << bad.error;
    EXPECT_TRUE(openvdb_mapped()) << "the mold ran without OpenVDB?";

    Input coarse(meshes, {number_param("sample_spacing", SNOWFX_PARAM_FLOAT, 0.1), number_param("rays", SNOWFX_PARAM_INT, 4),
                          number_param("voxel_size", SNOWFX_PARAM_FLOAT, 0.05)});
    const Outcome m = run(api, "mold", coarse);
    ASSERT_EQ(m.status, SNOWFX_OK) << m.error;
    EXPECT_GT(m.triangles, 0u);
}

TEST(PluginVdbLibrary, AMissingVdbLibraryIsAOneLineErrorNamingIt) {
    // The plugin alone in a folder: every generator is published, the other ones run, the vdb ones fail.
    const fs::path dir = fs::path(SNOWFX_TEST_TMP) / "plugin_without_vdb";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path copy = dir / "snowfx_snow.so";
    fs::copy_file(SNOWFX_PLUGIN_PATH, copy);
    const snowfx_plugin_api* api = load(copy.string());
    EXPECT_TRUE(has_generator(api, "mold") && has_generator(api, "grains"));
    Input flake({}, {number_param("radius", SNOWFX_PARAM_INT, 20), number_param("image_size", SNOWFX_PARAM_INT, 32)});
    EXPECT_EQ(run(api, "flakes", flake).status, SNOWFX_OK);
    Mesh plane = grid_plane(1, 2);
    std::vector<snowfx_mesh_in> meshes = {plane.view()};
    for (const char* id : {"mold", "grains"}) {
        const Outcome r = run(api, id, Input(meshes, {}));
        EXPECT_EQ(r.status, SNOWFX_ERROR_INTERNAL) << r.error;
        const std::string expect = std::string(id) + ": cannot load the plugin's OpenVDB generators (" +
                                   (dir / "snowfx_snow_vdb.so").string() + "): ";
        EXPECT_EQ(r.error.rfind(expect, 0), 0u) << r.error;
        EXPECT_EQ(r.error.find('\n'), std::string::npos) << r.error;
    }
}

TEST(PluginVdbLibrary, ExportsOnlyItsRegistry) {
    const fs::path vdb = fs::path(SNOWFX_PLUGIN_PATH).parent_path() / "snowfx_snow_vdb.so";
    ASSERT_TRUE(fs::exists(vdb)) << vdb << " is missing (built with the plugin)";
    FILE* f = popen(("nm -D --defined-only " + vdb.string()).c_str(), "r");
    ASSERT_NE(f, nullptr);
    std::string out;
    char buf[4096];
    for (size_t n; (n = fread(buf, 1, sizeof buf, f)) > 0;) out.append(buf, n);
    ASSERT_EQ(pclose(f), 0) << "nm failed on " << vdb;
    std::istringstream lines(out);
    std::vector<std::string> symbols;
    for (std::string line; std::getline(lines, line);)
        if (!line.empty()) symbols.push_back(line);
    ASSERT_EQ(symbols.size(), 1u) << out;
    EXPECT_NE(symbols[0].find(" T snowfx_snow_vdb_generators"), std::string::npos) << symbols[0];
}
