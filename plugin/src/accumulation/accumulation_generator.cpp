// Generator "accumulation": falling snow accumulating on a heightfield
// (after "A Naive Approach to Snow Simulation", Wattamwar & Karelina), animated.
//
// Frame N shows the state after N / fps seconds of snowfall, simulated from
// t = 0 with a fixed step; a checkpoint of the latest state is kept in memory
// per process, and a frame earlier than the checkpoint restarts from zero, so
// any frame computed alone equals the same frame of a full run.
//
// Parameters (metres, seconds, degrees): the table in param_table() below is
// their one description (name, type, default, range, unit, doc); `snowfx
// generators --markdown` prints it as docs/parameters/generators.md#accumulation,
// and docs/accumulation.md explains the model. An emitter_mesh is an input
// mesh (list it in the generator's targets or occluders so the host passes
// it); it emits and is never terrain.
// Outputs: mesh "snow" (closed; "snow_depth", "whiteness"), mesh "terrain"
// (perlin only; "color"), instances (or points) "falling_snow", stats (snow volume and depth,
// the steepest snow slope, snow over the border, particle counts).
#include "accumulation/accumulation_generator.h"
#include "snowfx/common/constants.h"
#include "snowfx/common/snow_types.h"
#include "abi/generator.h"

#include "accumulation/meshing.h"
#include "accumulation/particle_flakes.h"
#include "accumulation/simulation.h"
#include "accumulation/terrain.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>

namespace snowfx::plugin::accumulation {
namespace {

using plugin::ParamDef;

constexpr auto& num = ParamRow::number;
constexpr auto& vec = ParamRow::vec3;
constexpr auto& choice = ParamRow::choice;

constexpr double kInf = 1e300;
constexpr auto F = SNOWFX_PARAM_FLOAT;
constexpr auto I = SNOWFX_PARAM_INT;
constexpr auto B = SNOWFX_PARAM_BOOL;

// The angles of the shared snow-type table (the cover's snow_type presets),
// steepest first; the default is fresh, fluffy snow's.
std::string repose_doc() {
    return "Angle of repose of the lying snow (loose dry snow: " + common::snow_type_angles() + ").";
}

std::vector<ParamDef> param_table() {
    return {
        num("pool", I, 100000, 1, 2147483648.0, "", "Particles in the fixed pool."),
        choice("fall_preset", "custom", "custom|crystal_slow|crystal|aggregate|aggregate_heavy",
               "Terminal speed preset: 0.3, 0.5, 1.0, 1.5 m/s; custom uses terminal_speed."),
        num("terminal_speed", F, 1.0, 0, kInf, "m/s", "Still-air fall speed (fall_preset = custom)."),
        num("flurry", F, 0.15, 0, kInf, "m/s", "Standard deviation of the horizontal jitter velocity."),
        num("lifespan", F, 30, 0, kInf, "s", "Maximum life of a particle."),
        num("birth_ramp", F, 0, 0, kInf, "s", "The pool comes alive progressively over this time."),
        choice("emitter", "sky", "sky|point|disc|rectangle|mesh",
               "Where the snow is born: the sky over the whole grid, or a point, disc, rectangle or mesh (a pour)."),
        num("spawn_height", F, 3, 0, kInf, "m", "Sky: bottom above the highest ground."),
        num("spawn_depth", F, 1, 0, kInf, "m", "Sky: thickness."),
        num("accumulation_rate", F, 0.04, 0, kInf, "m/s", "Sky: flat-ground depth growth in steady state."),
        vec("emitter_position", {0, 3, 0}, "m", "Point, disc or rectangle emitter: centre (y is its height)."),
        num("emitter_radius", F, 0.1, 0, kInf, "m", "Disc emitter: radius."),
        vec("emitter_size", {1, 0, 1}, "m", "Rectangle emitter: sides along x and z (y unused)."),
        ParamRow::text("emitter_mesh", SNOWFX_PARAM_STRING, "", "Mesh emitter: name of an input mesh (a target or occluder) whose surface emits."),
        num("emitter_rate", F, 0.01, 0, kInf, "m^3/s", "Point, disc, rectangle or mesh emitter: lying snow per second."),
        num("hits_to_white", F, 4, 0, kInf, "", "Particle hits that turn the ground white."),
        num("epsilon", F, 1e-3, 0, kInf, "m", "Collision tolerance above the surface."),
        num("wind", B, 0, 0, 1, "", "Wind on/off."),
        vec("wind_direction", {1, 0, 0}, "", "Wind direction (x and z used)."),
        num("wind_speed", F, 2, 0, kInf, "m/s", "Mean wind speed."),
        num("wind_gust", F, 0.3, 0, kInf, "", "Relative gust amplitude."),
        num("wind_gust_scale", F, 4, 0, kInf, "m", "Size of a gust."),
        num("wind_gust_period", F, 3, 0, kInf, "s", "Time scale of gust changes."),
        num("stabilisation", B, 1, 0, 1, "", "Exact angle of repose at every step, and wind drift of the lying snow."),
        num("repose_angle", F, common::find_snow_type("fluffy")->repose_deg, 10, 89.9, "deg", repose_doc()),
        choice("border", "closed", "closed|open",
               "Grid edge: closed (a mirror, snow stays) or open (snow slides off and is counted)."),
        num("drift_every", I, 4, 1, 1e9, "steps", "Steps between wind-drift passes."),
        num("drift_threshold", F, 15, 0, 89.9, "deg", "Lee slopes steeper than this lose snow downwind."),
        num("drift_rate", F, 0.3, 0, 0.5, "", "Fraction of the lee excess moved per sweep."),
        num("drift_sweeps", I, 1, 0, 1e6, "", "Drift sweeps per pass."),
        num("time_step", F, 1.0 / 48.0, -kInf, kInf, "s", "Fixed simulation step dt."),
        choice("terrain", "perlin", "perlin|meshes", "Perlin hills, or the target meshes rasterised from above."),
        num("resolution", I, 256, 2, 16384, "", "Heightfield nodes per side."),
        num("terrain_size", F, 20, 0, kInf, "m", "Side of the square Perlin terrain."),
        num("terrain_height", F, 2, 0, kInf, "m", "Height scale of the hills."),
        num("terrain_frequency", F, 0.12, 0, kInf, "1/m", "Base frequency of the height noise."),
        num("terrain_octaves", I, 5, 1, 16, "", "Octaves of the height noise."),
        num("color_frequency", F, 0.3, 0, kInf, "1/m", "Base frequency of the colour noise."),
        num("color_octaves", I, 3, 1, 16, "", "Octaves of the colour noise (separate from height)."),
        vec("color_low", {0.10, 0.13, 0.06}, "", "Terrain colour at one end of the noise (linear Rec.709)."),
        vec("color_high", {0.22, 0.18, 0.11}, "", "Terrain colour at the other end."),
        num("particles_output", B, 1, 0, 1, "", "Emit the live particles."),
        choice("particle_look", "flakes", "flakes|spheres",
               "Live particles as snowflake instances (crystals and aggregates, motion-blurred) or as spheres."),
        num("particle_radius", F, 0.006, 0, kInf, "m", "Half the mean flake size (or the mean sphere radius)."),
        num("mesh_bias", F, 0.002, 0, kInf, "m", "Snow mesh sunk into the ground so bare ground shows."),
    };
}

// The emitter mesh: the input mesh of that name (world-space triangles).
const plugin::InputMesh* emitter_mesh(const plugin::Context& ctx, const plugin::Params& p) {
    if (p.get_string("emitter") != "mesh") return nullptr;
    const std::string& name = p.get_string("emitter_mesh");
    for (const plugin::InputMesh& m : ctx.meshes())
        if (m.name == name) return &m;
    throw plugin::InvalidArgument("emitter_mesh: expected the name of an input mesh (list the object in the "
                                  "generator's targets or occluders), got '" + name + "'");
}

EmitterSettings emitter_from(const plugin::Context& ctx, const plugin::Params& p) {
    EmitterSettings e;
    const std::string& shape = p.get_string("emitter");
    using Shape = EmitterSettings::Shape;
    e.shape = shape == "point" ? Shape::point
              : shape == "disc" ? Shape::disc
              : shape == "rectangle" ? Shape::rectangle
              : shape == "mesh" ? Shape::mesh
                                : Shape::sky;
    e.position = p.get_vec3("emitter_position");
    e.radius = p.get_float("emitter_radius");
    const glm::dvec3 size = p.get_vec3("emitter_size");
    e.size = glm::dvec2(size.x, size.z);
    e.rate = p.get_float("emitter_rate");
    if (const plugin::InputMesh* m = emitter_mesh(ctx, p))
        for (uint32_t v : m->indices) e.triangles.push_back(glm::dvec3(m->positions.at(v)));
    return e;
}

SimulationSettings settings_from(const plugin::Context& ctx, const plugin::Params& p) {
    SimulationSettings s;
    s.pool = p.get_int("pool");
    const std::string& preset = p.get_string("fall_preset");
    s.terminal_speed = preset == "crystal_slow" ? 0.3
                       : preset == "crystal"    ? 0.5
                       : preset == "aggregate"  ? 1.0
                       : preset == "aggregate_heavy" ? 1.5
                                                     : p.get_float("terminal_speed");
    s.flurry = p.get_float("flurry");
    s.lifespan = p.get_float("lifespan");
    s.birth_ramp = p.get_float("birth_ramp");
    s.emitter = emitter_from(ctx, p);
    s.spawn_height = p.get_float("spawn_height");
    s.spawn_depth = p.get_float("spawn_depth");
    s.accumulation_rate = p.get_float("accumulation_rate");
    s.hits_to_white = p.get_float("hits_to_white");
    s.epsilon = p.get_float("epsilon");
    s.wind.enabled = p.get_bool("wind");
    const glm::dvec3 d = p.get_vec3("wind_direction");
    s.wind.direction = glm::dvec2(d.x, d.z);
    s.wind.speed = p.get_float("wind_speed");
    s.wind.gust = p.get_float("wind_gust");
    s.wind.gust_scale = p.get_float("wind_gust_scale");
    s.wind.gust_period = p.get_float("wind_gust_period");
    s.stabilisation = p.get_bool("stabilisation");
    s.repose.angle_deg = p.get_float("repose_angle");
    s.repose.open_border = p.get_string("border") == "open";
    s.drift_every = int(p.get_int("drift_every"));
    s.drift.threshold_deg = p.get_float("drift_threshold");
    s.drift.rate = p.get_float("drift_rate");
    s.drift_sweeps = int(p.get_int("drift_sweeps"));
    s.time_step = p.get_float("time_step");
    validate(s);
    return s;
}

TerrainSettings terrain_from(const plugin::Params& p) {
    TerrainSettings t;
    t.resolution = int(p.get_int("resolution"));
    t.size = p.get_float("terrain_size");
    if (!(t.size > 0)) throw plugin::InvalidArgument("terrain_size: expected > 0 m, got 0");
    t.height = p.get_float("terrain_height");
    t.frequency = p.get_float("terrain_frequency");
    t.octaves = int(p.get_int("terrain_octaves"));
    t.color_frequency = p.get_float("color_frequency");
    t.color_octaves = int(p.get_int("color_octaves"));
    t.color_low = p.get_vec3("color_low");
    t.color_high = p.get_vec3("color_high");
    return t;
}

// FNV-1a over everything that determines the simulation (not the frame).
struct Hasher {
    uint64_t h = 1469598103934665603ull;
    void bytes(const void* p, size_t n) {
        const auto* c = static_cast<const unsigned char*>(p);
        for (size_t i = 0; i < n; ++i) { h ^= c[i]; h *= 1099511628211ull; }
    }
    template <class T> void pod(const T& v) { bytes(&v, sizeof v); }
};

uint64_t state_key(const plugin::Context& ctx, const plugin::Params& p, bool meshes) {
    Hasher h;
    h.pod(ctx.seed());
    for (const auto& [name, v] : p.values()) {
        h.bytes(name.data(), name.size());
        h.bytes(v.number, sizeof v.number);
        h.bytes(v.string.data(), v.string.size());
    }
    const plugin::InputMesh* emitter = emitter_mesh(ctx, p);
    if (emitter) {
        h.bytes(emitter->positions.data(), emitter->positions.size() * sizeof(glm::vec3));
        h.bytes(emitter->indices.data(), emitter->indices.size() * sizeof(uint32_t));
    }
    if (meshes)
        for (const plugin::InputMesh& m : ctx.meshes()) {
            if (!(m.flags & SNOWFX_MESH_TARGET) || &m == emitter) continue;
            h.bytes(m.positions.data(), m.positions.size() * sizeof(glm::vec3));
            h.bytes(m.indices.data(), m.indices.size() * sizeof(uint32_t));
        }
    return h.h;
}

struct Checkpoint {
    std::mutex mutex;
    uint64_t key = 0;
    std::unique_ptr<Simulation> sim;
};
Checkpoint& checkpoint() {
    static Checkpoint c;
    return c;
}

// Memory per heightfield node (its fields, the closed snow mesh and the
// terrain mesh) and per pool particle (state and output sphere), here and as
// the renderer holds them: measured 1.39 KB a node (resolution 1024) and
// ~100 B a particle (docs/reliability.md).
constexpr double kBytesPerNode = 1400, kBytesPerParticle = 200;

void run(const plugin::Context& ctx, const plugin::Params& p, plugin::Output& out) {
    const SimulationSettings settings = settings_from(ctx, p);
    const TerrainSettings terrain = terrain_from(p);
    // Before the heightfield and the pool exist.
    const double nodes = double(terrain.resolution) * double(terrain.resolution);
    plugin::require_memory(&ctx, "resolution", nodes * kBytesPerNode,
                           "a " + std::to_string(terrain.resolution) + "^2 heightfield");
    plugin::require_memory(&ctx, "pool", double(settings.pool) * kBytesPerParticle + nodes * kBytesPerNode,
                           std::to_string(settings.pool) + " particles (and the heightfield)");
    const bool from_meshes = p.get_string("terrain") == "meshes";
    if (ctx.frame() < 0)
        throw plugin::InvalidArgument("frame: expected >= 0, got " + std::to_string(ctx.frame()));

    const uint64_t key = state_key(ctx, p, from_meshes);
    Checkpoint& cp = checkpoint();
    std::lock_guard<std::mutex> lock(cp.mutex);
    auto fresh = [&] {
        Heightfield ground;
        if (from_meshes) {
            std::vector<MeshView> views;
            const plugin::InputMesh* emitter = emitter_mesh(ctx, p);
            for (const plugin::InputMesh& m : ctx.meshes())
                if ((m.flags & SNOWFX_MESH_TARGET) && &m != emitter) views.push_back({&m.positions, &m.indices});
            if (views.empty())
                throw plugin::InvalidArgument("terrain: 'meshes' needs at least one input mesh with SNOWFX_MESH_TARGET");
            ground = rasterise_meshes(views, terrain.resolution, 0.0);
        } else {
            ground = make_perlin_terrain(terrain, ctx.seed());
        }
        return std::make_unique<Simulation>(settings, std::move(ground), ctx.seed());
    };
    if (!cp.sim || cp.key != key) {
        cp.sim.reset();
        cp.sim = fresh();
        cp.key = key;
    }
    const uint64_t target = cp.sim->steps_for_frame(ctx.frame(), ctx.fps());
    if (cp.sim->steps_done() > target) cp.sim = fresh();  // an earlier frame: replay from zero
    const uint64_t start = cp.sim->steps_done();
    try {
        cp.sim->advance_to(target, [&](uint64_t s) {
            ctx.check_cancel();
            if ((s & 15) == 0) ctx.progress("accumulation", double(s - start) / double(std::max<uint64_t>(1, target - start)));
        });
    } catch (...) {
        cp.sim.reset();  // a half-advanced state is fine, but keep it simple: drop it
        throw;
    }
    const Simulation& sim = *cp.sim;
    const Heightfield& f = sim.field();

    out.meshes.push_back(snow_mesh(f, p.get_float("mesh_bias"), settings.hits_to_white));
    if (!from_meshes) {
        out.meshes.push_back(terrain_mesh(f, terrain_colors(terrain, f, ctx.seed()), settings.hits_to_white));
    }
    if (p.get_bool("particles_output") && p.get_string("particle_look") == "spheres")
        out.points.push_back(particle_points(sim.particles().pool(), p.get_float("particle_radius"), ctx.seed(),
                                             sim.steps_done()));
    if (p.get_bool("particles_output") && p.get_string("particle_look") == "flakes") {
        ParticleFlakeSettings look;
        look.radius = p.get_float("particle_radius");
        look.shutter = ctx.shutter();
        look.seed = ctx.seed();
        append_particle_flakes(sim.particles().pool(), look, &ctx, out);
    }
    double max_depth = 0;
    for (size_t k = 0; k < f.size(); ++k) max_depth = std::max(max_depth, f.depth(k));
    const double area = (f.x1() - f.x0()) * (f.z1() - f.z0());
    int64_t alive = 0;
    for (uint8_t a : sim.particles().pool().alive) alive += a;
    out.stats.push_back({"snow_volume", f.snow_volume(), "m^3"});
    out.stats.push_back({"mean_depth", f.snow_volume() / area, "m"});
    out.stats.push_back({"max_depth", max_depth, "m"});
    out.stats.push_back({"max_snow_slope", std::atan(max_snow_slope(f)) * 180.0 / common::kPi, "deg"});
    out.stats.push_back({"snow_outflow", sim.quanta_volume(sim.totals().outflow_quanta), "m^3"});
    out.stats.push_back({"snow_off_grid", sim.quanta_volume(sim.totals().lost_quanta), "m^3"});
    out.stats.push_back({"particles_alive", double(alive), ""});
    out.stats.push_back({"deposits", double(sim.totals().deposits), ""});
    out.stats.push_back({"particles_lost", double(sim.totals().lost + sim.totals().expired), ""});
    out.stats.push_back({"simulated_time", double(sim.steps_done()) * sim.dt(), "s"});
}

plugin::Generator make_generator() {
    plugin::Generator g;
    g.id = "accumulation";
    g.doc = "Falling snow particles accumulating on Perlin terrain or target meshes, with angle-of-repose "
            "and wind stabilisation; animated (frame N = N / fps seconds of snowfall).";
    g.flags = SNOWFX_GENERATOR_ANIMATED;
    g.params = param_table();
    g.run = run;
    return g;
}

const plugin::Registrar registrar(make_generator());

}  // namespace

const plugin::Generator& accumulation_generator() {
    const plugin::Generator* g = plugin::find_generator("accumulation");
    if (!g) throw std::logic_error("accumulation generator not registered");
    return *g;
}

void clear_accumulation_cache() {
    Checkpoint& cp = checkpoint();
    std::lock_guard<std::mutex> lock(cp.mutex);
    cp.sim.reset();
    cp.key = 0;
}

}  // namespace snowfx::plugin::accumulation
