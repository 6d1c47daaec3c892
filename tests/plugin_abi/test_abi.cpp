// The plugin's C ABI, exercised through dlopen exactly as a host uses it.
#include "plugin_fixture.h"

#include <tbb/global_control.h>

#include <cstdio>
#include <memory>
#include <sstream>

using namespace snowfx::test;

namespace {

LoadedPlugin& plugin() {
    static LoadedPlugin p;
    return p;
}

std::string run_command(const std::string& cmd, int* status) {
    std::string out;
    FILE* f = popen(cmd.c_str(), "r");
    if (!f) return out;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
    *status = pclose(f);
    return out;
}

// Every byte of a result's meshes, points and stats.
std::string serialize(const snowfx_output& o) {
    std::string s;
    auto put = [&](const void* p, size_t n) { if (n) s.append(static_cast<const char*>(p), n); };
    for (uint32_t m = 0; m < o.mesh_count; ++m) {
        const auto& mesh = o.meshes[m];
        s += mesh.name;
        put(mesh.positions, mesh.vertex_count * 12ull);
        if (mesh.normals) put(mesh.normals, mesh.vertex_count * 12ull);
        put(mesh.indices, mesh.triangle_count * 12ull);
        for (uint32_t a = 0; a < mesh.attribute_count; ++a)
            put(mesh.attributes[a].data, mesh.vertex_count * 4ull * mesh.attributes[a].components);
    }
    for (uint32_t p = 0; p < o.points_count; ++p) put(o.points[p].xyzr, o.points[p].count * 16ull);
    for (uint32_t k = 0; k < o.stat_count; ++k) put(&o.stats[k].value, sizeof(double));
    return s;
}

struct Result {
    snowfx_status status;
    std::string error;
    std::string bytes;
    const snowfx_output* out = nullptr;
    snowfx_result* r = nullptr;
    ~Result() { if (r) plugin().api->release(r); }
};

std::unique_ptr<Result> generate(const char* id, const Input& input) {
    const snowfx_generate_input& in = input.in;
    auto res = std::make_unique<Result>();
    res->status = plugin().api->generate(id, &in, &res->r);
    if (res->status == SNOWFX_OK) {
        res->out = plugin().api->result_output(res->r);
        res->bytes = serialize(*res->out);
    } else {
        res->error = plugin().api->last_error();
        EXPECT_EQ(res->r, nullptr);
    }
    return res;
}

// A table on a ground plane: occlusion, stability and resampling all at work.
struct TableScene {
    Mesh ground = grid_plane(4, 4), top = box({-0.5f, 1.0f, -0.5f}, {0.5f, 1.1f, 0.5f});
    std::vector<snowfx_mesh_in> views;
    TableScene() {
        ground.object_id = 1, top.object_id = 2;
        views = {ground.view(), top.view()};
    }
};

}  // namespace

TEST(PluginAbi, ExportsExactlyOneSymbol) {
    int status = -1;
    std::string out = run_command(std::string("nm -D --defined-only ") + SNOWFX_PLUGIN_PATH, &status);
    ASSERT_EQ(status, 0) << "nm failed on " << SNOWFX_PLUGIN_PATH;
    std::istringstream lines(out);
    std::vector<std::string> symbols;
    for (std::string line; std::getline(lines, line);)
        if (!line.empty()) symbols.push_back(line);
    ASSERT_EQ(symbols.size(), 1u) << out;
    EXPECT_NE(symbols[0].find(" T snowfx_plugin_entry"), std::string::npos) << symbols[0];
}

TEST(PluginAbi, RefusesAnotherMajorVersionWithAClearMessage) {
    for (uint32_t major : {0u, 2u, 7u}) {
        const snowfx_plugin_api* api = reinterpret_cast<const snowfx_plugin_api*>(1);
        const char* err = nullptr;
        EXPECT_EQ(plugin().entry(major, 3, &api, &err), SNOWFX_ERROR_VERSION);
        EXPECT_EQ(api, nullptr);
        ASSERT_NE(err, nullptr);
        std::string e = err;
        EXPECT_NE(e.find("host ABI version " + std::to_string(major) + ".3"), std::string::npos) << e;
        EXPECT_NE(e.find("plugin's ABI version " + std::to_string(SNOWFX_ABI_VERSION_MAJOR) + "." + std::to_string(SNOWFX_ABI_VERSION_MINOR)), std::string::npos) << e;
    }
}

TEST(PluginAbi, AcceptsTheSameMajorVersionAndFillsTheTable) {
    const snowfx_plugin_api* api = nullptr;
    ASSERT_EQ(plugin().entry(1, 0, &api, nullptr), SNOWFX_OK);
    ASSERT_NE(api, nullptr);
    EXPECT_EQ(api->struct_size, sizeof(snowfx_plugin_api));
    EXPECT_EQ(api->abi_major, 1u);
    EXPECT_TRUE(api->generator && api->generate && api->result_output && api->release && api->output_hash &&
                api->last_error);
    EXPECT_EQ(api->generator(api->generator_count), nullptr);
}

TEST(PluginAbi, PublishesAConsistentSchema) {
    const auto* api = plugin().api;
    bool has_cover = false;
    std::string previous;
    for (uint32_t g = 0; g < api->generator_count; ++g) {
        const snowfx_generator_desc* d = api->generator(g);
        ASSERT_NE(d, nullptr);
        EXPECT_EQ(d->struct_size, sizeof(snowfx_generator_desc));
        EXPECT_LT(previous, std::string(d->id)) << "generators sorted by id";
        previous = d->id;
        has_cover |= std::string(d->id) == "cover";
        for (uint32_t p = 0; p < d->param_count; ++p) {
            const snowfx_param_desc& q = d->params[p];
            SCOPED_TRACE(std::string(d->id) + "." + q.name);
            EXPECT_EQ(q.struct_size, sizeof(snowfx_param_desc));
            EXPECT_TRUE(q.doc && *q.doc) << "every parameter is documented";
            EXPECT_NE(q.unit, nullptr);
            if (q.type == SNOWFX_PARAM_ENUM) {
                ASSERT_TRUE(q.enum_values && q.default_string);
                EXPECT_NE((std::string("|") + q.enum_values + "|").find(std::string("|") + q.default_string + "|"),
                          std::string::npos);
            } else if (q.type != SNOWFX_PARAM_STRING) {
                int comps = q.type == SNOWFX_PARAM_VEC3 ? 3 : 1;
                for (int k = 0; k < comps; ++k) {
                    EXPECT_GE(q.default_number[k], q.min_value);
                    EXPECT_LE(q.default_number[k], q.max_value);
                }
            }
            for (uint32_t o = 0; o < p; ++o) EXPECT_STRNE(d->params[o].name, q.name) << "names unique";
        }
    }
    EXPECT_TRUE(has_cover);
}

TEST(PluginAbi, BadParametersAreInvalidArgumentsNamingTheParameter) {
    Mesh plane = grid_plane(2, 1);
    std::vector<snowfx_mesh_in> meshes = {plane.view()};
    struct Case { snowfx_param_value v; const char* expect; };
    const Case cases[] = {
        {number_param("no_such_knob", SNOWFX_PARAM_FLOAT, 1), "no_such_knob: unknown parameter"},
        {number_param("depth", SNOWFX_PARAM_VEC3, 1, 2, 3), "depth: expected float, got vec3"},
        {number_param("depth", SNOWFX_PARAM_FLOAT, -0.1), "depth: expected a value in [0, 1000], got -0.1"},
        {number_param("spread", SNOWFX_PARAM_FLOAT, 95), "spread: expected a value in [0, 90], got 95"},
        {number_param("rays", SNOWFX_PARAM_INT, 2.5), "rays: expected an integer, got 2.5"},
        {number_param("occlusion", SNOWFX_PARAM_BOOL, 3), "occlusion: expected a bool (0 or 1), got 3"},
        {number_param("fall_direction", SNOWFX_PARAM_VEC3, 0, 0, 0), "fall_direction: expected a non-zero vector"},
        {number_param("fall_direction", SNOWFX_PARAM_VEC3, 0, std::nan(""), 0), "fall_direction: expected a finite number"},
        {string_param("snow_type", SNOWFX_PARAM_ENUM, "slush"), "snow_type: expected one of fluffy|fine|granular|coarse"},
    };
    for (const Case& c : cases) {
        Input in(meshes, {c.v});
        auto r = generate("cover", in);
        EXPECT_EQ(r->status, SNOWFX_ERROR_INVALID_ARGUMENT) << c.expect;
        EXPECT_NE(r->error.find(c.expect), std::string::npos) << "got: " << r->error;
        EXPECT_EQ(r->error.rfind("cover: ", 0), 0u) << "prefixed with the generator: " << r->error;
    }
    // The same parameter twice.
    Input twice(meshes, {number_param("depth", SNOWFX_PARAM_FLOAT, 0.1),
                         number_param("depth", SNOWFX_PARAM_FLOAT, 0.2)});
    EXPECT_NE(generate("cover", twice)->error.find("depth: given twice"), std::string::npos);
}

TEST(PluginAbi, BadMeshesAreInvalidArguments) {
    Mesh plane = grid_plane(2, 1);
    plane.indices[4] = 99;
    std::vector<snowfx_mesh_in> meshes = {plane.view()};
    auto r = generate("cover", Input(meshes, {}));
    EXPECT_EQ(r->status, SNOWFX_ERROR_INVALID_ARGUMENT);
    EXPECT_NE(r->error.find("meshes[0] 'plane': indices[4] = 99 is out of range"), std::string::npos) << r->error;

    Mesh nan_plane = grid_plane(2, 1);
    nan_plane.positions[1] = std::nanf("");
    meshes = {nan_plane.view()};
    r = generate("cover", Input(meshes, {}));
    EXPECT_NE(r->error.find("positions[0] is not finite"), std::string::npos) << r->error;

    Mesh masked = grid_plane(2, 1);
    masked.mask = {1, 1, 1, 1, 1, 1, 1, 1};
    meshes = {masked.view()};
    meshes[0].attributes = &masked.mask_attr;
    masked.mask_attr.components = 2;
    r = generate("cover", Input(meshes, {}));
    EXPECT_NE(r->error.find("attribute 'mask': expected 1 or 3 components, got 2"), std::string::npos) << r->error;

    Input small({}, {});
    small.in.struct_size = 8;
    r = generate("cover", small);
    EXPECT_NE(r->error.find("input.struct_size"), std::string::npos) << r->error;
}

TEST(PluginAbi, UnknownGeneratorIsNotFound) {
    snowfx_result* r = nullptr;
    Input input({}, {});
    const snowfx_generate_input& in = input.in;
    EXPECT_EQ(plugin().api->generate("no_such_generator", &in, &r), SNOWFX_ERROR_NOT_FOUND);
    EXPECT_NE(std::string(plugin().api->last_error()).find("no_such_generator"), std::string::npos);
    uint64_t h;
    EXPECT_EQ(plugin().api->output_hash("no_such_generator", &in, &h), SNOWFX_ERROR_NOT_FOUND);
}

TEST(PluginAbi, SameInputGivesIdenticalBytesWhateverTheThreadCount) {
    TableScene scene;
    std::vector<snowfx_param_value> params = {number_param("spread", SNOWFX_PARAM_FLOAT, 10),
                                              number_param("rays", SNOWFX_PARAM_INT, 16),
                                              number_param("sample_spacing", SNOWFX_PARAM_FLOAT, 0.08)};
    Input in(scene.views, params, 42);
    std::string one, two, again;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        auto r = generate("cover", in);
        ASSERT_EQ(r->status, SNOWFX_OK) << r->error;
        one = r->bytes;
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = generate("cover", in)->bytes;
        again = generate("cover", in)->bytes;
    }
    ASSERT_GT(one.size(), 1000u);
    EXPECT_TRUE(one == two) << "1 thread vs 2 threads differ";
    EXPECT_TRUE(two == again) << "two runs differ";
    Input other_seed(scene.views, params, 43);
    EXPECT_FALSE(generate("cover", other_seed)->bytes == one) << "the seed drives the ray jitter";
}

TEST(PluginAbi, OutputHashCoversParametersMeshesAndSeed) {
    TableScene scene;
    auto h = [&](const Input& input) {
        uint64_t v = 0;
        EXPECT_EQ(plugin().api->output_hash("cover", &input.in, &v), SNOWFX_OK) << plugin().api->last_error();
        return v;
    };
    const uint64_t base = h(Input(scene.views, {}));
    EXPECT_EQ(base, h(Input(scene.views, {})));
    EXPECT_EQ(base, h(Input(scene.views, {number_param("depth", SNOWFX_PARAM_FLOAT, 0.1)})))
        << "an explicit default hashes like the default";
    EXPECT_NE(base, h(Input(scene.views, {number_param("depth", SNOWFX_PARAM_FLOAT, 0.2)})));
    EXPECT_NE(base, h(Input(scene.views, {}, 2)));
    Input moved(scene.views, {});
    moved.in.frame = 12, moved.in.time = 0.5;
    EXPECT_EQ(base, h(moved)) << "cover is not animated: time and frame do not matter";
    scene.ground.positions[1] += 0.01f;
    EXPECT_NE(base, h(Input(scene.views, {})));
    uint64_t v;
    Input bad(scene.views, {number_param("depth", SNOWFX_PARAM_FLOAT, -1)});
    EXPECT_EQ(plugin().api->output_hash("cover", &bad.in, &v), SNOWFX_ERROR_INVALID_ARGUMENT);
}

namespace {
struct HostState { int progress_calls = 0; int cancel_after = -1; int polls = 0; };
void on_progress(void* u, const char*, double) { static_cast<HostState*>(u)->progress_calls++; }
int on_cancelled(void* u) {
    auto* s = static_cast<HostState*>(u);
    return s->cancel_after >= 0 && ++s->polls > s->cancel_after;
}
}  // namespace

TEST(PluginAbi, ReportsProgressAndHonoursCancel) {
    TableScene scene;
    HostState state;
    snowfx_host host{sizeof(snowfx_host), &state, nullptr, on_progress, on_cancelled, 0};
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);  // the counters are not atomic
    Input in(scene.views, {number_param("sample_spacing", SNOWFX_PARAM_FLOAT, 0.08)});
    in.in.host = &host;
    auto ok = generate("cover", in);
    EXPECT_EQ(ok->status, SNOWFX_OK) << ok->error;
    EXPECT_GT(state.progress_calls, 0);
    state.cancel_after = 0;
    auto cancelled = generate("cover", in);
    EXPECT_EQ(cancelled->status, SNOWFX_ERROR_CANCELLED);
    EXPECT_NE(cancelled->error.find("cancelled"), std::string::npos) << cancelled->error;
}

TEST(PluginAbi, CHostLoadsThePluginAndRunsTheCover) {
    int status = -1;
    std::string out = run_command(std::string(SNOWFX_C_HOST) + " " + SNOWFX_PLUGIN_PATH + " 2>&1", &status);
    EXPECT_EQ(status, 0) << out;
    EXPECT_NE(out.find("generator cover"), std::string::npos) << out;
    EXPECT_NE(out.find("C host OK"), std::string::npos) << out;
}
