#include "flakes/flake_prototypes.h"

#include "abi/generator.h"
#include "flakes/flake_image.h"

#include <algorithm>

namespace snowfx::plugin::flakes {

std::vector<ParamDef> flake_params(int count_default, double diameter_default) {
    const auto num = ParamRow::number;
    const auto F = SNOWFX_PARAM_FLOAT, I = SNOWFX_PARAM_INT;
    std::vector<ParamDef> t = {
        num("alpha", F, 1.0, 0.0, 1e9, "", "Diffusion rate alpha of Reiter's automaton; stable up to 8/3 (rejected above), warns above 2."),
        num("beta", F, 0.4, 0.0, 0.999, "", "Background vapour level beta: ~0.35-0.45 dendrites, 0.5-0.6 sectored plates, -> 1 plates with holes."),
        num("gamma", F, 0.001, 0.0, 1.0, "", "Vapour added to receptive cells per step: larger fills in towards plates."),
        num("radius", I, 100, 4, 1000, "cells", "Euclidean radius of the growth domain in lattice cells (flake resolution)."),
        num("noise", F, 0.0, 0.0, 0.5, "", "Background noise amplitude: initial vapour beta + noise*(2u-1), 12-fold symmetric."),
        num("gamma_jitter", F, 0.0, 0.0, 1.0, "", "Relative per-step jitter of gamma (same for every cell)."),
        num("max_steps", I, 200000, 1, 1e7, "steps", "Growth stops here if the flake has not reached the domain edge."),
        num("flake_count", I, count_default, 1, 256, "", "Number of flakes: variation 0 is the base parameters, the others nearby variations."),
        num("variation_alpha", F, 0.002, 0.0, 0.5, "", "Variations: alpha offset range +-variation_alpha (keeps outline and speed, changes side branches)."),
        num("variation_beta", F, 0.002, 0.0, 0.2, "", "Variations: beta offset range +-variation_beta."),
        num("variation_gamma", F, 0.1, 0.0, 1.0, "", "Variations: relative gamma range gamma*(1 +- variation_gamma)."),
        num("variation_noise", F, 0.0, 0.0, 0.2, "", "Variations: added background noise in [0, variation_noise)."),
        num("diameter", F, diameter_default, 1e-5, 1.0, "m", "Prototype diameter, outline tip to tip (real single crystals 1-5 mm)."),
        num("aspect", F, 50.0, 2.0, 1000.0, "", "Diameter / nominal thickness (real plates and dendrites 30-100)."),
        num("triangle_budget", I, 4000, 100, 1e7, "triangles", "Upper bound on each prototype's triangle count (outline and relief simplified to fit)."),
        num("image_size", I, 256, 0, 8192, "px", "Side of each crystal image output (0: no images)."),
    };
    t.push_back(ParamRow::choice("relief", "auto", "auto|age|freeze",
                           "Thickness relief source: age map s-1 (auto when gamma > 0), or freeze time (auto when gamma = 0)."));
    return t;
}

FlakeSettings flake_settings(const Params& p, uint64_t seed) {
    FlakeSettings s;
    s.growth.alpha = p.get_float("alpha");
    s.growth.beta = p.get_float("beta");
    s.growth.gamma = p.get_float("gamma");
    s.growth.radius = int(p.get_int("radius"));
    s.growth.noise = p.get_float("noise");
    s.growth.gamma_jitter = p.get_float("gamma_jitter");
    s.growth.max_steps = int(p.get_int("max_steps"));
    s.growth.seed = seed;
    s.count = int(p.get_int("flake_count"));
    s.spread.alpha = p.get_float("variation_alpha");
    s.spread.beta = p.get_float("variation_beta");
    s.spread.gamma = p.get_float("variation_gamma");
    s.spread.noise = p.get_float("variation_noise");
    s.mesh.diameter = p.get_float("diameter");
    s.mesh.aspect = p.get_float("aspect");
    s.mesh.triangle_budget = p.get_int("triangle_budget");
    s.mesh.relief = parse_relief_source(p.get_string("relief"));
    s.image_size = int(p.get_int("image_size"));
    validate(s.growth);
    validate(s.mesh);
    validate(s.spread);
    return s;
}

void append_flake_prototypes(const FlakeSettings& s, const Context* ctx, Output& out) {
    auto warn = [&](const std::string& w) { if (ctx) ctx->log(SNOWFX_LOG_WARNING, "flakes: " + w); };
    size_t grid_bytes = 0;
    auto on_step = [&](int step) {
        if (ctx && (step & 255) == 0) ctx->check_cancel();
    };
    for_each_variation(s.growth, s.spread, s.count, [&](int i, const FlakeField& field) {
        grid_bytes = std::max(grid_bytes, field.memory_bytes());
        const std::string name = "flake_" + std::to_string(i);
        const FlakeRaster raster(field, s.mesh.relief);  // shared by the mesh and the image
        FlakeMesh fm = mesh_flake(raster, s.mesh);
        OutMesh m;
        m.name = name;
        m.material = "ice";
        m.positions = std::move(fm.positions);
        m.indices = std::move(fm.indices);
        out.stats.push_back({name + ".steps", double(field.steps()), "steps"});
        out.stats.push_back({name + ".fill_fraction", field.fill_fraction(), ""});
        out.stats.push_back({name + ".triangles", double(m.indices.size() / 3), "triangles"});
        out.stats.push_back({name + ".holes_filled", double(fm.holes_filled), ""});
        out.prototypes.push_back(std::move(m));
        if (s.image_size > 0) {
            FlakeImage img = render_flake_image(raster, s.image_size);
            OutImage oi;
            oi.name = name;
            oi.width = uint32_t(img.width);
            oi.height = uint32_t(img.height);
            oi.channels = 3;
            oi.pixels = std::move(img.rgb);
            out.images.push_back(std::move(oi));
        }
        if (ctx) ctx->progress("flakes", double(i + 1) / s.count);
    }, warn, on_step);
    out.stats.push_back({"flakes_grid_bytes", double(grid_bytes), "B"});
}

}  // namespace snowfx::plugin::flakes
