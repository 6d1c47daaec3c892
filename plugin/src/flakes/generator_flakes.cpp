// Generator "flakes": procedural snow crystals (Reiter's automaton, see
// flake_growth.h) as instanceable prototypes.
//
// Parameters (flake_prototypes.cpp holds the table):
//   alpha, beta, gamma      Reiter's diffusion rate, background vapour, added vapour
//   radius                  growth domain radius in cells (resolution)
//   noise, gamma_jitter     background noise and per-step gamma jitter (by seed, 12-fold symmetric)
//   max_steps               growth cap
//   flake_count             N prototypes: variation 0 = the base, others bounded offsets
//   variation_alpha/_beta/_gamma/_noise   the offset ranges (flake_variations.h)
//   diameter, aspect        physical size (m) and diameter/thickness
//   triangle_budget         per-prototype triangle bound
//   relief                  auto|age|freeze thickness source
//   image_size              crystal image side (px), 0 = none
// Outputs: prototypes flake_<i> (closed meshes in prototype space, the flake in
// the x-y plane centred at the origin, material "ice", IOR 1.31), images
// flake_<i> (RGB, linear), stats flake_<i>.steps/.fill_fraction/.triangles,
// flakes_grid_bytes.
#include "flakes/generator_flakes.h"

#include "flakes/flake_prototypes.h"

namespace snowfx::plugin::flakes {

Generator make_flakes() {
    Generator g;
    g.id = "flakes";
    g.doc = "Procedural snow crystals (Reiter's hexagonal automaton on a 12-fold symmetric wedge): N deterministic "
            "variations of one flake as watertight ice prototypes of physical size, plus an image of each crystal.";
    g.flags = 0;
    g.params = flake_params(1, 0.003);
    g.run = [](const Context& ctx, const Params& p, Output& out) {
        append_flake_prototypes(flake_settings(p, ctx.seed()), &ctx, out);
    };
    return g;
}

namespace {
const Registrar registrar(make_flakes());
}  // namespace

}  // namespace snowfx::plugin::flakes
