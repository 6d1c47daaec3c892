// Generator "snowfall" (animated): falling snow whose particles each carry an
// instance of a procedural flake prototype (snowfall_motion.h: the motion;
// snowfall_physics.h: sizes, kinds and speeds; flakes/: the prototypes).
//
// Parameters: the table in snowfall_params() below is their one description
// (name, type, default, range, unit, doc), with every "flakes" parameter for
// the crystal prototypes; `snowfx generators --markdown` prints it as
// docs/parameters/generators.md#snowfall, and docs/snowfall.md explains the
// model (flake sizes and speeds from a snowfall rate, visibility, wind, haze).
// Outputs: prototypes flake_<i> then aggregate_<i> (material "ice"), one OutInstances "snowfall" with
// motion_steps = 2 (transforms at the frame time and at time + shutter, so flakes streak), one
// particle medium "snowfall" (ABI 1.1) describing them; stats instance_count, bytes_per_instance
// (4-byte prototype id + 2 × 12 floats = 100 B), prototype_triangles, and in physical mode
// snowfall_rate, number_density, mean_fall_speed, water_content (g/m³), extinction (the drawn
// flakes' geometric σ along a horizontal line of sight, 1/m: what the image loses per metre),
// visibility (meteorological, Q_ext = 2), crystal_fraction.
#include "snowfall/snowfall_generator.h"
#include "snowfx/common/constants.h"
#include "abi/generator.h"

#include "flakes/flake_population.h"
#include "snowfall/snowfall_motion.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace snowfx::plugin::snowfall {
namespace {

constexpr auto& number = ParamRow::number;

// What one particle costs through a render: here its id, prototype id and
// two 3x4 transforms (108 B), in the host its copy and instance in the BVH:
// measured 776 B (4M particles, docs/reliability.md).
constexpr double kBytesPerParticle = 800;

std::string format_count(double n) {
    char b[32];
    std::snprintf(b, sizeof b, n < 1e15 ? "%.0f" : "%.3g", n);
    return b;
}
constexpr auto& vec3 = ParamRow::vec3;
constexpr auto& choice = ParamRow::choice;
using common::kPi;
constexpr double kExtinctionEfficiency = 2.0;  // Q_ext of flakes ≫ the wavelength (van de Hulst 1957)

std::vector<ParamDef> snowfall_params() {
    const auto F = SNOWFX_PARAM_FLOAT, I = SNOWFX_PARAM_INT;
    std::vector<ParamDef> t = {
        choice("size_model", "physical", "physical|uniform",
               "physical: flake kinds, sizes and speeds from a snowfall rate; uniform: the scale and fall speed ranges below."),
        number("snowfall_rate", F, 1.0, 0.01, 10, "mm/h", "Water-equivalent snowfall rate (1 mm/h: moderate snow, about 1 cm/h of fresh snow; 10: the heaviest)."),
        number("visibility", F, 0, 0, 1e6, "m", "> 0: the snowfall rate whose flakes leave this horizontal visibility (2 % contrast) instead of snowfall_rate."),
        choice("flake_type", "mixed", "crystals|aggregates|mixed|wet",
               "Single crystals, dry aggregates, both (crystal_fraction crystals), or wet aggregates (larger, fewer, faster)."),
        number("crystal_fraction", F, 0.3, 0, 1, "", "mixed: share of the flakes (by number) that are single crystals."),
        number("wet_growth", F, 1.6, 1, 4, "", "wet: melted flake sizes this many times the dry ones, at the same water flux."),
        number("min_diameter", F, 0.0005, 1e-5, 0.1, "m", "Smaller flakes are not drawn."),
        number("max_diameter", F, 0.025, 1e-4, 0.2, "m", "Larger flakes are not drawn."),
        number("speed_scatter", F, 0.2, 0, 1, "", "Log-normal spread of each flake's fall speed about its law."),
        number("aggregate_count", I, 6, 0, 64, "", "Aggregate (clump) prototypes, from 3 to aggregate_crystals crystals."),
        number("aggregate_crystals", I, 16, 3, 200, "", "Crystals in the largest clump prototype."),
        number("aggregate_crystal_diameter", F, 0.0025, 1e-4, 0.05, "m", "Size of the crystals inside a clump prototype."),
        choice("system", "multi", "single|multi", "single: one crystal prototype; multi: flake_count crystal prototypes."),
        choice("mode", "count", "count|rate", "count: a fixed number of particles in a periodic box; rate: particles per second from the top face."),
        number("count", I, -1, -1, 1e9, "", "Particles in the box (count mode); -1: the physical density times the box volume (uniform model: 100000)."),
        number("rate", F, -1, -1, 1e9, "1/s", "Particles born per second on the top face (rate mode); -1: the physical flux (uniform model: 20000)."),
        number("preroll", F, -1, -1, 1e6, "s", "Rate mode: the snowfall starts this long before t = 0 (-1: long enough to fill the box)."),
        vec3("box_min", {-2, 0, -2}, "m", "Lower corner of the particle volume."),
        vec3("box_max", {2, 4, 2}, "m", "Upper corner of the particle volume."),
        vec3("haze_margin", {0, 0, 0}, "m", "The snowfall continues this far beyond the box (x and z both sides, y above) as a homogeneous medium."),
        number("lod_disc_pixels", F, 3, 0, 1e6, "px", "Hint: flakes smaller than this on screen are drawn as discs of the same cross-section (0: never)."),
        number("lod_medium_pixels", F, 0.5, 0, 1e6, "px", "Hint: beyond the distance where the mean flake spans this many pixels, the medium stands in (0: never)."),
        choice("fall", "single_crystals", "single_crystals|aggregates|custom",
               "Uniform model: terminal velocity 0.3-0.5 m/s, 1-2 m/s, or custom fall_speed_min..max."),
        number("fall_speed_min", F, 0.3, 0.01, 20, "m/s", "Uniform model, custom fall: terminal velocity range, lower end."),
        number("fall_speed_max", F, 0.5, 0.01, 20, "m/s", "Uniform model, custom fall: terminal velocity range, upper end."),
        vec3("wind", {0, 0, 0}, "m/s", "Uniform wind the flakes follow through linear drag (tau = v_t / g)."),
        number("gust", F, 0, 0, 50, "m/s", "Amplitude of a sinusoidal gust along the wind."),
        number("gust_period", F, 4, 0.01, 1e4, "s", "Period of the gust."),
        number("flutter_amplitude", F, 0.01, 0, 1, "m", "Horizontal zig-zag amplitude of falling flakes."),
        number("flutter_frequency", F, 1.0, 0, 50, "Hz", "Zig-zag frequency (each particle +-30 %)."),
        number("tilt", F, 20, 0, 90, "deg", "Rocking amplitude of a falling crystal with its zig-zag."),
        number("tumble_rate", F, 30, 0, 3600, "deg/s", "Largest tumbling rate of aggregates (crystals spin at a quarter of it)."),
        number("scale_min", F, 0.2, 1e-4, 100, "", "Uniform model: instance scale range relative to the prototype, lower end."),
        number("scale_max", F, 0.4, 1e-4, 100, "", "Uniform model: instance scale range relative to the prototype, upper end."),
    };
    for (ParamDef& d : flakes::flake_params(6, 0.010)) {
        if (d.name == "radius") d.default_number[0] = 80;
        if (d.name == "image_size") d.default_number[0] = 0;
        t.push_back(std::move(d));
    }
    return t;
}

PhysicsSettings physics_settings(const Params& p, double rate, double crystal_ratio) {
    PhysicsSettings ps;
    ps.rate = rate;
    ps.mix = parse_flake_mix(p.get_string("flake_type"));
    ps.crystal_fraction = p.get_float("crystal_fraction");
    ps.wet_growth = p.get_float("wet_growth");
    ps.min_diameter = p.get_float("min_diameter");
    ps.max_diameter = p.get_float("max_diameter");
    ps.speed_scatter = p.get_float("speed_scatter");
    ps.crystal_melted_ratio = crystal_ratio;
    return ps;
}

SnowfallSettings motion_settings(const Params& p, uint64_t seed) {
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
    s.seed = seed;
    return s;
}

// The physical model's motion settings for `rate`: kinds, sizes and speeds,
// prototype layout, particle count or birth rate.
SnowfallSettings physical_motion(SnowfallSettings s, const Params& p, double rate, const flakes::FlakePopulation& pop) {
    auto physics = std::make_shared<SnowfallPhysics>(physics_settings(p, rate, pop.crystal_melted_ratio));
    s.physics = physics;
    s.prototype_count = uint32_t(pop.meshes.size());
    s.crystal_prototypes = uint32_t(pop.crystals);
    s.prototype_diameter = pop.diameter;
    // Speeds stay within [½, 2] of their laws: the slowest flake bounds the lifetimes.
    double slowest = 1e9;
    for (int k = 0; k < 3; ++k)
        if (physics->kind_fraction(FlakeKind(k)) > 0)
            slowest = std::min(slowest, fall_speed_law(FlakeKind(k), physics->settings().min_diameter * 1e3));
    s.fall_speed_min = 0.5 * slowest;
    s.fall_speed_max = 1e3;
    const glm::dvec3 size = s.box_max - s.box_min;
    if (!s.rate_mode && s.count < 0) s.count = int64_t(std::llround(physics->number_density() * size.x * size.y * size.z));
    if (s.rate_mode && s.rate < 0) s.rate = physics->number_density() * physics->mean_fall_speed() * size.x * size.z;
    return s;
}

// Geometric extinction (1/m) of a horizontal line of sight, as the host draws
// the flakes: the density times each flake's disc area × |cos| to a
// horizontal direction, averaged over azimuths ((2/π)·|horizontal part of the
// disc normal|) and over 4096 particles of the model. This is what the image
// loses per metre: the diffracted light (as much again) leaves a flake of
// D ≫ λ within ~λ/D ≈ 0.1–1 mrad of its direction, inside one pixel.
double horizontal_extinction(const SnowfallSettings& s, const flakes::FlakePopulation& pop) {
    const SnowfallMotion m(s);
    const int n = 4096;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const Particle part = m.particle(uint64_t(i));
        const glm::dmat3 r = m.state(part, 0).rotation;
        const float* d = &pop.discs[4 * part.prototype];
        const glm::dvec3 normal = glm::normalize(r * glm::dvec3(d[1], d[2], d[3]));
        sum += d[0] * part.scale * part.scale * (2 / kPi) * std::sqrt(std::max(0.0, 1 - normal.y * normal.y));
    }
    return s.physics->number_density() * sum / n;
}

// Meteorological visibility (m) of a geometric extinction σ: Koschmieder's
// 2 % contrast, Q_ext·σ·V = 3.912, with the extinction efficiency Q_ext = 2
// of particles much larger than the wavelength (the diffracted light is lost
// to a visibility meter or an observer's threshold as much as the blocked).
double meteorological_visibility(double sigma_geometric) { return 3.912 / (kExtinctionEfficiency * sigma_geometric); }

// The rate whose drawn flakes leave `visibility` (m), σ rising with the rate;
// bisection in log rate over the parameter's range (0.01–10 mm/h; beyond,
// the size cut holds back the largest flakes and σ stops rising).
double rate_for_visibility(double visibility, SnowfallSettings s, const Params& p, const flakes::FlakePopulation& pop) {
    const double target = 3.912 / (kExtinctionEfficiency * visibility);
    double lo = std::log(0.01), hi = std::log(10.0);
    auto sigma = [&](double log_rate) { return horizontal_extinction(physical_motion(s, p, std::exp(log_rate), pop), pop); };
    if (sigma(hi) < target)
        throw InvalidArgument("visibility: " + std::to_string(visibility) + " m is less than 10 mm/h of these flakes leave (" +
                              std::to_string(meteorological_visibility(sigma(hi))) + " m)");
    if (sigma(lo) > target) throw InvalidArgument("visibility: " + std::to_string(visibility) + " m is clearer than 0.01 mm/h of snow leaves");
    for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        (sigma(mid) < target ? lo : hi) = mid;
    }
    return std::exp(0.5 * (lo + hi));
}

void run_snowfall(const Context& ctx, const Params& p, Output& out) {
    const bool physical = p.get_string("size_model") == "physical";
    flakes::PopulationSettings ps;
    ps.crystals = flakes::flake_settings(p, ctx.seed());
    if (p.get_string("system") == "single") ps.crystals.count = 1;
    ps.crystals.image_size = 0;
    ps.aggregates = physical && p.get_string("flake_type") != "crystals" ? int(p.get_int("aggregate_count")) : 0;
    ps.max_crystals = int(p.get_int("aggregate_crystals"));
    ps.crystal_diameter = p.get_float("aggregate_crystal_diameter");
    const std::shared_ptr<const flakes::FlakePopulation> pop = flakes::flake_population(ps, &ctx);

    SnowfallSettings settings = motion_settings(p, ctx.seed());
    settings.prototype_count = uint32_t(pop->meshes.size());
    if (!physical) {
        if (settings.count < 0) settings.count = 100000;
        if (settings.rate < 0) settings.rate = 20000;
    }
    double rate = p.get_float("snowfall_rate");
    if (physical) {
        const double visibility = p.get_float("visibility");
        if (visibility > 0) rate = rate_for_visibility(visibility, settings, p, *pop);
        settings = physical_motion(settings, p, rate, *pop);
    }
    const SnowfallMotion motion(settings);

    out.prototypes = pop->meshes;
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

    // The particles as a medium: count mode fills the box uniformly; rate
    // mode's steady state holds rate × E[1/v] / top area per m³.
    const glm::dvec3 size = settings.box_max - settings.box_min;
    double density = double(settings.count) / (size.x * size.y * size.z);
    if (settings.rate_mode) {
        double inv_speed = 0;
        for (int i = 0; i < 4096; ++i) inv_speed += 1 / motion.particle(uint64_t(i)).fall_speed;
        density = settings.rate * inv_speed / 4096 / (size.x * size.z);
    }
    OutParticleMedium medium;
    medium.name = "snowfall";
    medium.instances = 0;
    const glm::dvec3 margin = glm::max(p.get_vec3("haze_margin"), glm::dvec3(0));
    medium.particle_min = glm::vec3(settings.box_min);
    medium.particle_max = glm::vec3(settings.box_max);
    medium.medium_min = glm::vec3(settings.box_min - glm::dvec3(margin.x, 0, margin.z));
    medium.medium_max = glm::vec3(settings.box_max + margin);
    medium.number_density = density;
    medium.prototype_discs = pop->discs;
    medium.disc_pixels = float(p.get_float("lod_disc_pixels"));
    medium.medium_pixels = float(p.get_float("lod_medium_pixels"));
    out.media.push_back(std::move(medium));

    const double bytes = double(inst.prototype_ids.size() * sizeof(uint32_t) + inst.transforms.size() * sizeof(float));
    out.stats.push_back({"instance_count", double(ids.size()), ""});
    out.stats.push_back({"bytes_per_instance", ids.empty() ? 0.0 : bytes / double(ids.size()), "B"});
    out.stats.push_back({"prototype_triangles", double(pop->triangles()), "triangles"});
    if (physical) {
        out.stats.push_back({"snowfall_rate", rate, "mm/h"});
        out.stats.push_back({"number_density", settings.physics->number_density(), "1/m^3"});
        out.stats.push_back({"mean_fall_speed", settings.physics->mean_fall_speed(), "m/s"});
        out.stats.push_back({"water_content", settings.physics->water_content() * 1e3, "g/m^3"});
        out.stats.push_back({"extinction", horizontal_extinction(settings, *pop), "1/m"});
        out.stats.push_back({"crystal_fraction", settings.physics->kind_fraction(FlakeKind::Crystal), ""});
        out.stats.push_back({"visibility", meteorological_visibility(horizontal_extinction(settings, *pop)), "m"});
    }
    out.instances.push_back(std::move(inst));
    ctx.progress("snowfall", 1.0);
}

}  // namespace

Generator make_snowfall() {
    Generator g;
    g.id = "snowfall";
    g.doc = "Falling snow of a given rate (mm/h) or visibility: single crystals and aggregates with measured size "
            "distributions and fall speeds, drag-following-wind, flutter and tumbling, deterministic by seed and time; "
            "each particle an instance (by id, with motion blur samples) of a procedural flake prototype, and the "
            "whole a particle medium the host may draw far away as haze.";
    g.flags = SNOWFX_GENERATOR_ANIMATED;
    g.params = snowfall_params();
    g.run = run_snowfall;
    return g;
}

namespace {
const Registrar registrar(make_snowfall());
}  // namespace

}  // namespace snowfx::plugin::snowfall
