// Generator "snowfall" (animated): falling snow whose particles each carry an
// instance of a procedural flake prototype (see snowfall_motion.h for the
// motion model, flakes/ for the prototypes).
//
// Parameters:
//   system            single|multi: one prototype on every particle, or flake_count prototypes
//                     each particle picks uniformly at random (by id)
//   mode              count|rate: `count` particles in a periodic box, or `rate` per second from the top face
//   count, rate, preroll
//   box_min, box_max  the spawn / periodic volume (m)
//   fall              single_crystals|aggregates|custom: terminal velocity 0.3–0.5 m/s, 1–2 m/s, or
//                     fall_speed_min..fall_speed_max
//   wind, gust, gust_period         air motion followed through linear drag τ = v_t/g
//   flutter_amplitude, flutter_frequency, tilt, tumble_rate
//   scale_min, scale_max            instance scale relative to the prototype (default 0.2–0.4 as in
//                                   the seed). With the default prototype diameter of 10 mm this gives
//                                   2–4 mm flakes, the size of real stellar dendrites; with 3 mm
//                                   prototypes (the "flakes" default) the same range gives 0.6–1.2 mm.
//   every "flakes" parameter (alpha, beta, gamma, radius, flake_count, diameter, triangle_budget ...)
//                     for the prototypes; flake_count defaults to 6, radius to 80 cells.
// Outputs: prototypes flake_<i> (material "ice"), one OutInstances "snowfall" with motion_steps = 2
// (transforms at the frame time and at time + shutter, so flakes streak), stats instance_count,
// bytes_per_instance (4-byte prototype id + 2 × 12 floats = 100 B: instances reference prototypes by id,
// geometry is never copied), prototype_triangles.
#include "snowfall/generator_snowfall.h"
#include "abi/param_defs.h"

#include "flakes/flake_prototypes.h"
#include "snowfall/snowfall_motion.h"

#include <tbb/parallel_for.h>

#include <cstdio>
#include <mutex>

namespace snowfx::plugin::snowfall {
namespace {

constexpr auto& number = number_param;

// What one particle costs through a render: here its id, prototype id and
// two 3x4 transforms (108 B), in the host its copy and instance in the BVH:
// measured 776 B (4M particles, docs/reliability.md).
constexpr double kBytesPerParticle = 800;

std::string format_count(double n) {
    char b[32];
    std::snprintf(b, sizeof b, n < 1e15 ? "%.0f" : "%.3g", n);
    return b;
}
constexpr auto& vec3 = vec3_param;
constexpr auto& choice = enum_param;

std::vector<ParamDef> snowfall_params() {
    const auto F = SNOWFX_PARAM_FLOAT, I = SNOWFX_PARAM_INT;
    std::vector<ParamDef> t = {
        choice("system", "multi", "single|multi", "single: one flake prototype on every particle; multi: flake_count prototypes picked at random."),
        choice("mode", "count", "count|rate", "count: a fixed number of particles in a periodic box; rate: particles per second from the top face."),
        number("count", I, 100000, 0, 1e9, "", "Particles in the box (count mode). Real single crystals: ~1e4 per m^3."),
        number("rate", F, 20000, 1e-3, 1e9, "1/s", "Particles born per second on the top face (rate mode)."),
        number("preroll", F, -1, -1, 1e6, "s", "Rate mode: the snowfall starts this long before t = 0 (-1: long enough to fill the box)."),
        vec3("box_min", {-2, 0, -2}, "m", "Lower corner of the snowfall volume."),
        vec3("box_max", {2, 4, 2}, "m", "Upper corner of the snowfall volume."),
        choice("fall", "single_crystals", "single_crystals|aggregates|custom",
               "Terminal velocity preset: single crystals 0.3-0.5 m/s, aggregates 1-2 m/s, or custom fall_speed_min..max."),
        number("fall_speed_min", F, 0.3, 0.01, 20, "m/s", "Custom terminal velocity range, lower end."),
        number("fall_speed_max", F, 0.5, 0.01, 20, "m/s", "Custom terminal velocity range, upper end."),
        vec3("wind", {0, 0, 0}, "m/s", "Uniform wind the flakes follow through linear drag (tau = v_t / g)."),
        number("gust", F, 0, 0, 50, "m/s", "Amplitude of a sinusoidal gust along the wind."),
        number("gust_period", F, 4, 0.01, 1e4, "s", "Period of the gust."),
        number("flutter_amplitude", F, 0.01, 0, 1, "m", "Horizontal zig-zag amplitude of falling plates."),
        number("flutter_frequency", F, 1.0, 0, 50, "Hz", "Zig-zag frequency (each particle +-30 %)."),
        number("tilt", F, 20, 0, 90, "deg", "Rocking amplitude of the plate with the zig-zag."),
        number("tumble_rate", F, 30, 0, 3600, "deg/s", "Largest tumbling rate about a random axis."),
        number("scale_min", F, 0.2, 1e-4, 100, "", "Instance scale range relative to the prototype, lower end (seed: 0.2)."),
        number("scale_max", F, 0.4, 1e-4, 100, "", "Instance scale range relative to the prototype, upper end (seed: 0.4)."),
    };
    for (ParamDef& d : flakes::flake_params(6, 0.010)) {
        if (d.name == "radius") d.default_number[0] = 80;
        if (d.name == "image_size") d.default_number[0] = 0;
        t.push_back(std::move(d));
    }
    return t;
}

SnowfallSettings snowfall_settings(const Params& p, uint64_t seed, uint32_t prototypes) {
    SnowfallSettings s;
    s.rate_mode = p.get_string("mode") == "rate";
    s.count = p.get_int("count");
    s.rate = p.get_float("rate");
    s.preroll = p.get_float("preroll");
    s.box_min = p.get_vec3("box_min");
    s.box_max = p.get_vec3("box_max");
    const std::string& fall = p.get_string("fall");
    if (fall == "single_crystals") { s.fall_speed_min = 0.3; s.fall_speed_max = 0.5; }
    else if (fall == "aggregates") { s.fall_speed_min = 1.0; s.fall_speed_max = 2.0; }
    else { s.fall_speed_min = p.get_float("fall_speed_min"); s.fall_speed_max = p.get_float("fall_speed_max"); }
    s.wind = p.get_vec3("wind");
    s.gust = p.get_float("gust");
    s.gust_period = p.get_float("gust_period");
    s.flutter_amplitude = p.get_float("flutter_amplitude");
    s.flutter_frequency = p.get_float("flutter_frequency");
    s.tilt = p.get_float("tilt");
    s.tumble_rate = p.get_float("tumble_rate");
    s.scale_min = p.get_float("scale_min");
    s.scale_max = p.get_float("scale_max");
    s.prototype_count = prototypes;
    s.seed = seed;
    return s;
}

// Prototypes depend only on the flake parameters, not on time: keep the last
// set so an animation does not regrow them every frame.
std::vector<OutMesh> cached_prototypes(const flakes::FlakeSettings& fs, const Context& ctx, const std::string& key) {
    static std::mutex mutex;
    static std::string cached_key;
    static std::vector<OutMesh> cached;
    std::lock_guard<std::mutex> lock(mutex);
    if (key != cached_key || cached.empty()) {
        Output tmp;
        flakes::append_flake_prototypes(fs, &ctx, tmp);
        cached = std::move(tmp.prototypes);
        cached_key = key;
    }
    return cached;  // a copy, made under the lock
}

// Only the flake parameters (and seed, count) decide the prototypes.
std::string flake_key(const Params& p, uint64_t seed, uint32_t count) {
    static const std::vector<ParamDef> flake_table = flakes::flake_params(6, 0.010);
    std::string key = std::to_string(seed) + "|" + std::to_string(count);
    for (const auto& [name, v] : p.values()) {
        bool is_flake = false;
        for (const ParamDef& d : flake_table) is_flake |= d.name == name;
        if (!is_flake) continue;
        char buf[96];  // %a: exact, so no two parameter values share a key
        std::snprintf(buf, sizeof buf, "%a,%a,%a", v.number[0], v.number[1], v.number[2]);
        key += "|" + name + "=" + buf + v.string;
    }
    return key;
}

void run_snowfall(const Context& ctx, const Params& p, Output& out) {
    flakes::FlakeSettings fs = flakes::flake_settings(p, ctx.seed());
    if (p.get_string("system") == "single") fs.count = 1;
    fs.image_size = 0;
    const SnowfallMotion motion(snowfall_settings(p, ctx.seed(), uint32_t(fs.count)));

    std::vector<OutMesh> protos = cached_prototypes(fs, ctx, flake_key(p, ctx.seed(), uint32_t(fs.count)));
    int64_t proto_triangles = 0;
    for (const OutMesh& m : protos) proto_triangles += int64_t(m.indices.size() / 3);
    out.prototypes = std::move(protos);

    const double t0 = ctx.time(), t1 = ctx.time() + ctx.shutter();
    // Before anything is allocated: the particle ids, prototype ids and two
    // motion-sample transforms per particle (kBytesPerParticle, snowfall_motion.h).
    const double n = motion.candidates(t0);
    require_memory(&ctx, motion.settings().rate_mode ? "rate" : "count",
                   n * kBytesPerParticle, format_count(n) + " falling particles");
    const std::vector<uint64_t> ids = motion.alive(t0, [&ctx] { ctx.check_cancel(); });
    OutInstances inst;
    inst.name = "snowfall";
    inst.motion_steps = 2;
    inst.prototype_ids.resize(ids.size());
    inst.transforms.resize(ids.size() * 2 * 12);
    tbb::parallel_for(size_t(0), ids.size(), size_t(4096), [&](size_t begin) {
        ctx.check_cancel();  // thrown out of parallel_for, which stops the other chunks
        for (size_t i = begin, end = std::min(ids.size(), begin + 4096); i < end; ++i) {
            const Particle part = motion.particle(ids[i]);
            inst.prototype_ids[i] = part.prototype;
            const ParticleState open = motion.state(part, t0), close = motion.state(part, t1);
            const glm::dvec3 offset = motion.wrap_offset(open.position);  // same for both samples
            const ParticleState* samples[2] = {&open, &close};
            for (int k = 0; k < 2; ++k) {
                float* m = &inst.transforms[(i * 2 + k) * 12];
                const glm::dmat3& r = samples[k]->rotation;
                for (int c = 0; c < 3; ++c)
                    for (int row = 0; row < 3; ++row) m[c * 3 + row] = float(r[c][row] * part.scale);
                const glm::dvec3 x = samples[k]->position + offset;
                m[9] = float(x.x); m[10] = float(x.y); m[11] = float(x.z);
            }
        }
    });
    const double bytes = double(inst.prototype_ids.size() * sizeof(uint32_t) + inst.transforms.size() * sizeof(float));
    out.stats.push_back({"instance_count", double(ids.size()), ""});
    out.stats.push_back({"bytes_per_instance", ids.empty() ? 0.0 : bytes / double(ids.size()), "B"});
    out.stats.push_back({"prototype_triangles", double(proto_triangles), "triangles"});
    out.instances.push_back(std::move(inst));
    ctx.progress("snowfall", 1.0);
}

}  // namespace

Generator make_snowfall() {
    Generator g;
    g.id = "snowfall";
    g.doc = "Falling snow: particles with drag-following-wind, flutter and tumbling, deterministic by seed and "
            "time, each carrying an instance (by id, with motion blur samples) of one of the procedural flake "
            "prototypes.";
    g.flags = SNOWFX_GENERATOR_ANIMATED;
    g.params = snowfall_params();
    g.run = run_snowfall;
    return g;
}

namespace {
const Registrar registrar(make_snowfall());
}  // namespace

}  // namespace snowfx::plugin::snowfall
