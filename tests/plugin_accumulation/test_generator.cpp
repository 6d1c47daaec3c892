// The "accumulation" generator through the internal generator interface:
// outputs, closed snow mesh, frame independence, parameter errors.
#include "accumulation/accumulation_generator.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

using namespace snowfx;
using namespace snowfx::plugin::accumulation;

namespace {

snowfx_param_value number(const char* name, snowfx_param_type type, double v) {
    snowfx_param_value p{};
    p.struct_size = sizeof p;
    p.name = name;
    p.type = type;
    p.number[0] = v;
    return p;
}

std::vector<snowfx_param_value> small_params() {
    return {number("pool", SNOWFX_PARAM_INT, 3000), number("resolution", SNOWFX_PARAM_INT, 40),
            number("terrain_size", SNOWFX_PARAM_FLOAT, 4.0), number("spawn_height", SNOWFX_PARAM_FLOAT, 1.0),
            number("accumulation_rate", SNOWFX_PARAM_FLOAT, 0.05)};
}

plugin::Output generate(std::vector<snowfx_param_value> params, int frame, uint64_t seed = 11,
                        const snowfx_mesh_in* mesh = nullptr) {
    snowfx_generate_input in{};
    in.struct_size = sizeof in;
    in.params = params.data();
    in.param_count = uint32_t(params.size());
    in.meshes = mesh;
    in.mesh_count = mesh ? 1 : 0;
    in.seed = seed;
    in.frame = frame;
    in.fps = 24;
    in.time = frame / 24.0;
    const plugin::Generator& g = accumulation_generator();
    const plugin::Context ctx(in);
    plugin::Output out;
    g.run(ctx, plugin::Params::from_input(g.params, in), out);
    return out;
}

std::string error_of(std::vector<snowfx_param_value> params) {
    try {
        generate(std::move(params), 1);
    } catch (const plugin::InvalidArgument& e) {
        return e.what();
    }
    return "";
}

const plugin::OutMesh& mesh(const plugin::Output& o, const std::string& name) {
    for (const auto& m : o.meshes)
        if (m.name == name) return m;
    throw std::runtime_error("no mesh " + name);
}

// One input mesh over `pos` (x, y, z triples) and `idx`, untransformed.
snowfx_mesh_in input_mesh(const char* name, const std::vector<float>& pos, const std::vector<uint32_t>& idx,
                          uint32_t flags = SNOWFX_MESH_TARGET) {
    snowfx_mesh_in m{};
    m.struct_size = sizeof m;
    m.name = name;
    m.object_id = 1;
    m.flags = flags;
    const float identity[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    std::copy(identity, identity + 12, m.transform);
    m.vertex_count = uint32_t(pos.size() / 3);
    m.positions = pos.data();
    m.triangle_count = uint32_t(idx.size() / 3);
    m.indices = idx.data();
    return m;
}

}  // namespace

TEST(Generator, IsAnimatedAndEmitsSnowTerrainAndParticles) {
    const plugin::Generator& g = accumulation_generator();
    EXPECT_EQ(g.id, "accumulation");
    EXPECT_TRUE(g.flags & SNOWFX_GENERATOR_ANIMATED);
    clear_accumulation_cache();
    const plugin::Output o = generate(small_params(), 24);
    const plugin::OutMesh& snow = mesh(o, "snow");
    const plugin::OutMesh& terrain = mesh(o, "terrain");
    EXPECT_EQ(snow.material, "snow");
    EXPECT_EQ(terrain.material, "terrain");
    ASSERT_EQ(snow.attributes.size(), 2u);
    EXPECT_EQ(snow.attributes[0].name, "snow_depth");
    EXPECT_EQ(snow.attributes[0].data.size(), snow.positions.size());
    ASSERT_EQ(terrain.attributes.size(), 1u);
    EXPECT_EQ(terrain.attributes[0].name, "color");
    EXPECT_EQ(terrain.attributes[0].data.size(), 3 * terrain.positions.size());
    double depth_max = 0;
    for (float d : snow.attributes[0].data) depth_max = std::max(depth_max, double(d));
    EXPECT_GT(depth_max, 0.0) << "no snow after one second";
    // The live particles are flake instances (particle_flakes.h), two motion samples each.
    EXPECT_TRUE(o.points.empty());
    ASSERT_EQ(o.instances.size(), 1u);
    const plugin::OutInstances& flakes = o.instances[0];
    EXPECT_GT(flakes.prototype_ids.size(), 1000u);
    ASSERT_EQ(flakes.motion_steps, 2u);
    ASSERT_EQ(flakes.transforms.size(), flakes.prototype_ids.size() * 24);
    for (uint32_t id : flakes.prototype_ids) ASSERT_LT(id, o.prototypes.size());
    ASSERT_EQ(o.media.size(), 1u);
    EXPECT_EQ(o.media[0].prototype_discs.size(), 4 * o.prototypes.size());
    // The spheres remain on request.
    std::vector<snowfx_param_value> spheres = small_params();
    snowfx_param_value look{};
    look.struct_size = sizeof look;
    look.name = "particle_look";
    look.type = SNOWFX_PARAM_ENUM;
    look.string = "spheres";
    spheres.push_back(look);
    clear_accumulation_cache();
    const plugin::Output os = generate(spheres, 24);
    ASSERT_EQ(os.points.size(), 1u);
    EXPECT_EQ(os.points[0].xyzr.size(), flakes.prototype_ids.size());
    for (const auto& p : os.points[0].xyzr) ASSERT_GT(p.w, 0.0f);
}

TEST(Generator, SnowMeshIsClosedAndConsistentlyOriented) {
    clear_accumulation_cache();
    const plugin::Output o = generate(small_params(), 12);
    const plugin::OutMesh& m = mesh(o, "snow");
    // Every directed edge appears once and its reverse once: watertight,
    // 2-manifold, consistently oriented.
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (size_t t = 0; t < m.indices.size(); t += 3)
        for (int e = 0; e < 3; ++e) ++directed[{m.indices[t + e], m.indices[t + (e + 1) % 3]}];
    for (const auto& [edge, count] : directed) {
        ASSERT_EQ(count, 1) << "edge used twice in the same direction";
        ASSERT_EQ(directed.count({edge.second, edge.first}), 1u) << "open edge";
    }
    // Outward orientation: the signed volume is positive.
    double volume = 0;
    for (size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]), c(m.positions[m.indices[t + 2]]);
        volume += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
    EXPECT_GT(volume, 0.0);
    // The enclosed volume is the snow plus the bias layer under it: the
    // integral of the top vertices' snow_depth + bias over the grid's
    // triangles (cell (a, b; c, d) split along b-c), exactly.
    const size_t n = m.positions.size() / 2;
    const int side = int(std::lround(std::sqrt(double(n))));
    ASSERT_EQ(size_t(side) * size_t(side), n);
    const double dx = double(m.positions[1].x - m.positions[0].x);
    const std::vector<float>& depth = m.attributes[0].data;
    double snow = 0, layer = 0;
    for (int j = 0; j + 1 < side; ++j)
        for (int i = 0; i + 1 < side; ++i) {
            const size_t k = size_t(j) * side + i;
            const double a = depth[k], b = depth[k + 1], c = depth[k + side], d = depth[k + side + 1];
            snow += (a + 2 * b + 2 * c + d) * dx * dx / 6;
            layer += 0.002 * dx * dx;
        }
    ASSERT_GT(snow, 0.01);
    EXPECT_NEAR(volume, snow + layer, 1e-5 * volume);
}

TEST(Generator, AFrameComputedAloneEqualsTheSameFrameOfAFullRun) {
    clear_accumulation_cache();
    plugin::Output sequential;
    for (int f = 1; f <= 8; ++f) sequential = generate(small_params(), f);
    clear_accumulation_cache();
    const plugin::Output alone = generate(small_params(), 8);
    generate(small_params(), 12);                                   // checkpoint past frame 8 ...
    const plugin::Output replayed = generate(small_params(), 8);   // ... so this replays from zero
    EXPECT_TRUE(mesh(sequential, "snow").positions == mesh(alone, "snow").positions);
    EXPECT_TRUE(mesh(sequential, "snow").positions == mesh(replayed, "snow").positions);
    EXPECT_TRUE(sequential.instances[0].transforms == alone.instances[0].transforms);
    EXPECT_TRUE(sequential.instances[0].transforms == replayed.instances[0].transforms);
    const plugin::Output later = generate(small_params(), 9);
    EXPECT_FALSE(mesh(later, "snow").positions == mesh(alone, "snow").positions) << "frames do not change";
}

snowfx_param_value text(const char* name, snowfx_param_type type, const char* v) {
    snowfx_param_value p{};
    p.struct_size = sizeof p;
    p.name = name;
    p.type = type;
    p.string = v;
    return p;
}

// Determinism: the snow is the same bit for bit on one thread and on two,
// for snow from the sky with wind (settling, drift, repose passes) and for a
// pour (snow rolling down a growing cone). 64 rows: several bands of the
// repose solver's parallel passes.
TEST(Generator, OneThreadAndTwoThreadsGiveTheSameSnow) {
    snowfx_param_value centre = number("emitter_position", SNOWFX_PARAM_VEC3, 0.3);
    centre.number[1] = 1.5;
    centre.number[2] = -0.2;
    const std::vector<std::vector<snowfx_param_value>> scenes{
        {number("resolution", SNOWFX_PARAM_INT, 64), number("wind", SNOWFX_PARAM_BOOL, 1),
         number("accumulation_rate", SNOWFX_PARAM_FLOAT, 0.2)},
        {number("resolution", SNOWFX_PARAM_INT, 64), text("emitter", SNOWFX_PARAM_ENUM, "disc"), centre,
         number("emitter_radius", SNOWFX_PARAM_FLOAT, 0.2), number("emitter_rate", SNOWFX_PARAM_FLOAT, 0.02)},
    };
    for (size_t scene = 0; scene < scenes.size(); ++scene) {
        std::vector<snowfx_param_value> params = small_params();
        for (const snowfx_param_value& v : scenes[scene]) {  // override or add
            auto same = [&](const snowfx_param_value& q) { return std::string(q.name) == v.name; };
            const auto at = std::find_if(params.begin(), params.end(), same);
            if (at != params.end()) *at = v; else params.push_back(v);
        }
        auto snow_on = [&](int threads) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
            clear_accumulation_cache();
            return mesh(generate(params, 48), "snow");
        };
        const plugin::OutMesh one = snow_on(1), two = snow_on(2);
        double depth_max = 0;
        for (float d : one.attributes[0].data) depth_max = std::max(depth_max, double(d));
        ASSERT_GT(depth_max, 0.05) << "scene " << scene << ": too little snow to test anything";
        EXPECT_TRUE(one.positions == two.positions) << "scene " << scene;
        EXPECT_TRUE(one.attributes[0].data == two.attributes[0].data) << "scene " << scene;
    }
}

TEST(Generator, RasterisesTargetMeshesIntoTheHeightfield) {
    // A 4 m ground quad with a 1 m box-like plateau (a raised quad at 0.5 m)
    // as one target mesh; snow falls on it, no terrain mesh is emitted.
    const std::vector<float> pos{-2, 0, -2, 2, 0, -2, 2, 0, 2, -2, 0, 2,
                                 -0.5f, 0.5f, -0.5f, 0.5f, 0.5f, -0.5f, 0.5f, 0.5f, 0.5f, -0.5f, 0.5f, 0.5f};
    const std::vector<uint32_t> idx{0, 2, 1, 0, 3, 2, 4, 6, 5, 4, 7, 6};
    snowfx_mesh_in mesh_in = input_mesh("ground", pos, idx);
    auto params = small_params();
    snowfx_param_value terrain{};
    terrain.struct_size = sizeof terrain;
    terrain.name = "terrain";
    terrain.type = SNOWFX_PARAM_ENUM;
    terrain.string = "meshes";
    params.push_back(terrain);
    clear_accumulation_cache();
    const plugin::Output out = generate(params, 48, 3, &mesh_in);
    ASSERT_EQ(out.meshes.size(), 1u);
    const plugin::OutMesh& snow = out.meshes[0];
    EXPECT_EQ(snow.name, "snow");
    // The top vertices follow the rasterised ground plus snow: the plateau
    // at 0.5 m, the ground at 0 m.
    const size_t n = snow.positions.size() / 2;
    int on_plateau = 0, on_ground = 0;
    for (size_t k = 0; k < n; ++k) {
        const glm::vec3 p = snow.positions[k];
        const float ground = (std::fabs(p.x) < 0.49f && std::fabs(p.z) < 0.49f) ? 0.5f : 0.0f;
        if (std::fabs(p.x) > 0.45f && std::fabs(p.x) < 0.55f) continue;  // the plateau edge
        if (std::fabs(p.z) > 0.45f && std::fabs(p.z) < 0.55f) continue;
        const float depth = snow.attributes[0].data[k];
        ASSERT_NEAR(p.y, ground + depth - 0.002f, 1e-4f);
        (ground > 0 ? on_plateau : on_ground)++;
    }
    EXPECT_GT(on_plateau, 10);
    EXPECT_GT(on_ground, 100);
    // Without target meshes, 'meshes' is an error naming the parameter.
    try {
        generate(params, 48, 3);
        ADD_FAILURE() << "expected an error";
    } catch (const plugin::InvalidArgument& e) {
        EXPECT_EQ(std::string(e.what()).rfind("terrain:", 0), 0u) << e.what();
    }
}

TEST(Generator, AMeshEmitterPoursOnlyUnderItselfAndIsNotTerrain) {
    // A small quad 1.2 m up over one corner of the Perlin terrain is the
    // emitter (an occluder input); the snow lands under it only.
    const std::vector<float> pos{0.8f, 1.2f, 0.8f, 1.4f, 1.2f, 0.8f, 1.4f, 1.2f, 1.4f, 0.8f, 1.2f, 1.4f};
    const std::vector<uint32_t> idx{0, 2, 1, 0, 3, 2};
    snowfx_mesh_in mesh_in = input_mesh("sieve", pos, idx, SNOWFX_MESH_OCCLUDER);
    auto params = small_params();
    params.push_back(number("terrain_height", SNOWFX_PARAM_FLOAT, 0.0));
    params.push_back(number("flurry", SNOWFX_PARAM_FLOAT, 0.0));
    params.push_back(text("emitter", SNOWFX_PARAM_ENUM, "mesh"));
    params.push_back(text("emitter_mesh", SNOWFX_PARAM_STRING, "sieve"));
    params.push_back(number("emitter_rate", SNOWFX_PARAM_FLOAT, 0.01));
    clear_accumulation_cache();
    const plugin::Output out = generate(params, 48, 3, &mesh_in);
    const plugin::OutMesh& snow = mesh(out, "snow");
    double under = 0, elsewhere = 0;
    for (size_t k = 0; k < snow.positions.size() / 2; ++k) {
        const glm::vec3 p = snow.positions[k];
        const bool below = p.x > 0.7f && p.x < 1.5f && p.z > 0.7f && p.z < 1.5f;  // a cell's margin
        (below ? under : elsewhere) += snow.attributes[0].data[k];
    }
    EXPECT_GT(under, 0.0) << "no snow under the emitter";
    EXPECT_EQ(elsewhere, 0.0) << "snow away from the emitter";
    // An emitter name that is not an input is an error naming the parameter.
    params[params.size() - 2] = text("emitter_mesh", SNOWFX_PARAM_STRING, "nothing");
    try {
        generate(params, 48, 3, &mesh_in);
        ADD_FAILURE() << "expected an error";
    } catch (const plugin::InvalidArgument& e) {
        EXPECT_EQ(std::string(e.what()).rfind("emitter_mesh:", 0), 0u) << e.what();
    }
}

TEST(Generator, BadParametersGiveAnErrorNamingTheParameter) {
    EXPECT_EQ(error_of({number("pool", SNOWFX_PARAM_INT, -5)}).rfind("pool:", 0), 0u);
    EXPECT_EQ(error_of({number("time_step", SNOWFX_PARAM_FLOAT, 0)}).rfind("time_step:", 0), 0u);
    EXPECT_EQ(error_of({number("time_step", SNOWFX_PARAM_FLOAT, -1)}).rfind("time_step:", 0), 0u);
    snowfx_param_value nan_wind{};
    nan_wind.struct_size = sizeof nan_wind;
    nan_wind.name = "wind_direction";
    nan_wind.type = SNOWFX_PARAM_VEC3;
    nan_wind.number[0] = std::numeric_limits<double>::quiet_NaN();
    const std::string e = error_of({nan_wind});
    EXPECT_EQ(e.rfind("wind_direction:", 0), 0u) << e;
}

// Target meshes are user input: a mesh with no horizontal extent or with a
// non-finite vertex is an invalid-argument error naming 'terrain', never the
// heightfield's internal precondition (which reached the ABI as an internal
// error). The general class: every way the x-z bounds can be empty.
TEST(Generator, DegenerateTargetMeshesAreInvalidArguments) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<std::pair<std::string, std::vector<float>>> cases{
        {"a single point", {1, 0, 1, 1, 0, 1, 1, 0, 1}},
        {"a vertical line", {3, 0, -2, 3, 1, -2, 3, 2, -2}},
        {"a vertical line far away", {1e4f, 0, 1e4f, 1e4f, 5, 1e4f, 1e4f, 9, 1e4f}},
        {"a NaN vertex", {0, 0, 0, 1, 0, 0, nan, 0, 1}},      // refused by the context
        {"an infinite vertex", {0, 0, 0, 1, 0, inf, 0, 0, 1}},  // refused by the context
    };
    const std::vector<uint32_t> idx{0, 1, 2};
    for (const auto& [what, pos] : cases) {
        snowfx_mesh_in mesh_in = input_mesh("target", pos, idx);
        auto params = small_params();
        params.push_back(text("terrain", SNOWFX_PARAM_ENUM, "meshes"));
        clear_accumulation_cache();
        try {
            generate(params, 2, 3, &mesh_in);
            ADD_FAILURE() << what << ": expected an error";
        } catch (const plugin::InvalidArgument& e) {
            const std::string m = e.what();
            EXPECT_TRUE(m.rfind("terrain:", 0) == 0 || m.rfind("meshes[0]", 0) == 0) << what << ": " << m;
        } catch (const std::exception& e) {
            ADD_FAILURE() << what << ": not an invalid-argument error: " << e.what();
        }
    }
}
