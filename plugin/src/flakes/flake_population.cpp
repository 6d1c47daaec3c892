#include "flakes/flake_population.h"
#include "snowfx/common/constants.h"

#include "flakes/flake_aggregate.h"
#include "flakes/flake_cross_section.h"

#include <cmath>
#include <cstdio>
#include <mutex>

namespace snowfx::plugin::flakes {

namespace {

using common::kPi;

std::shared_ptr<FlakePopulation> build(const PopulationSettings& s, const Context* ctx) {
    auto pop = std::make_shared<FlakePopulation>();
    FlakeSettings fs = s.crystals;
    fs.image_size = 0;
    Output tmp;
    append_flake_prototypes(fs, ctx, tmp);
    pop->meshes = std::move(tmp.prototypes);
    pop->crystals = int(pop->meshes.size());
    double ratio_cubed = 0;
    std::vector<CrystalMesh> sources;
    for (const OutMesh& m : pop->meshes) {
        const double v = enclosed_volume(m.positions, m.indices);
        pop->diameter.push_back(fs.mesh.diameter);
        pop->ice_volume.push_back(v);
        // A crystal's face-on disc: its own face, normal z.
        const float area = float(projected_face_area(m.positions, m.indices, {0, 0, 1}));
        pop->discs.insert(pop->discs.end(), {area, 0.0f, 0.0f, 1.0f});
        // Melted diameter³ / D³ = (ice/water density) · 6 V / (π D³).
        ratio_cubed += 0.917 * 6 * v / (kPi * std::pow(fs.mesh.diameter, 3));
        sources.push_back({&m.positions, &m.indices, fs.mesh.diameter});
    }
    pop->crystal_melted_ratio = std::cbrt(ratio_cubed / double(pop->crystals));
    // `sources` points into the crystals: the clumps are appended only after all are built.
    std::vector<OutMesh> clumps;
    for (int i = 0; i < s.aggregates; ++i) {
        AggregateParams ap;
        // 3 .. max_crystals crystals, geometrically spaced.
        const double t = s.aggregates > 1 ? double(i) / (s.aggregates - 1) : 1.0;
        ap.crystals = std::max(1, int(std::lround(3 * std::pow(std::max(1.0, s.max_crystals / 3.0), t))));
        ap.crystal_diameter = s.crystal_diameter;
        ap.seed = fs.growth.seed;
        ap.index = i;
        AggregateMesh am = build_aggregate(sources, ap);
        OutMesh m;
        m.name = "aggregate_" + std::to_string(i);
        m.material = "ice";
        m.positions = std::move(am.positions);
        m.indices = std::move(am.indices);
        // Its size as the measurements that give the snowfall its sizes saw it
        // (Gunn and Marshall's and Holroyd's photographs and stains; Mitchell's
        // areas): the largest dimension of its silhouette, averaged over views,
        // not the 3-D extent (2 × its farthest vertex), which is ~1.2 times larger
        // and would draw each flake too small for its mass.
        pop->diameter.push_back(mean_projected_span(m.positions));
        pop->ice_volume.push_back(enclosed_volume(m.positions, m.indices));
        const float area = float(2 * mean_silhouette_area(m.positions, m.indices));
        pop->discs.insert(pop->discs.end(), {area, 0.0f, 0.0f, 1.0f});
        clumps.push_back(std::move(m));
        if (ctx) ctx->check_cancel();
    }
    for (OutMesh& m : clumps) pop->meshes.push_back(std::move(m));
    return pop;
}

// Everything that shapes the population, exactly (%a).
std::string key_of(const PopulationSettings& s) {
    const FlakeSettings& f = s.crystals;
    const GrowthParams& g = f.growth;
    char buf[512];
    std::snprintf(buf, sizeof buf, "%a %a %a %d %a %a %d %llu|%d %a %a %a %a|%a %a %lld %d|%d %d %a",
                  g.alpha, g.beta, g.gamma, g.radius, g.noise, g.gamma_jitter, g.max_steps,
                  (unsigned long long)g.seed, f.count, f.spread.alpha, f.spread.beta, f.spread.gamma, f.spread.noise,
                  f.mesh.diameter, f.mesh.aspect, (long long)f.mesh.triangle_budget, int(f.mesh.relief),
                  s.aggregates, s.max_crystals, s.crystal_diameter);
    return buf;
}

}  // namespace

size_t FlakePopulation::triangles() const {
    size_t n = 0;
    for (const OutMesh& m : meshes) n += m.indices.size() / 3;
    return n;
}

std::shared_ptr<const FlakePopulation> flake_population(const PopulationSettings& s, const Context* ctx) {
    if (s.aggregates < 0) throw InvalidArgument("aggregate_count: expected >= 0, got " + std::to_string(s.aggregates));
    if (s.aggregates > 0 && s.max_crystals < 3)
        throw InvalidArgument("aggregate_crystals: expected >= 3, got " + std::to_string(s.max_crystals));
    static std::mutex mutex;
    static std::string cached_key;
    static std::shared_ptr<const FlakePopulation> cached;
    const std::string key = key_of(s);
    std::lock_guard<std::mutex> lock(mutex);
    if (!cached || key != cached_key) {
        cached.reset();
        cached = build(s, ctx);
        cached_key = key;
    }
    return cached;
}

}  // namespace snowfx::plugin::flakes
