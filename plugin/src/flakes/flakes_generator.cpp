// Generator "flakes": procedural snow crystals (Reiter's automaton, see
// flake_growth.h) as instanceable prototypes.
//
// Parameters: the table in flake_prototypes.cpp is their one description
// (name, type, default, range, unit, doc); `snowfx generators --markdown`
// prints it as docs/parameters/generators.md#flakes, and docs/flakes.md
// explains the model. "arrange" also emits one instance per prototype, laid
// flat in a row: a ready close-up.
// Outputs: prototypes flake_<i> (closed meshes in prototype space, the flake in
// the x-y plane centred at the origin, material "ice", IOR 1.31), images
// flake_<i> (RGB, linear), stats flake_<i>.steps/.fill_fraction/.triangles,
// flakes_grid_bytes.
#include "flakes/flakes_generator.h"

#include "flakes/flake_prototypes.h"
#include "snowfx/common/constants.h"

#include <cmath>

namespace snowfx::plugin::flakes {

namespace {
// Prototype z (flake normal) → world +Y, tilted by ±8° about X, in a row.
OutInstances arranged_row(int count, double diameter) {
    OutInstances in;
    in.name = "flakes";
    in.motion_steps = 1;
    for (int i = 0; i < count; ++i) {
        const double tilt = (i % 2 ? 8.0 : -8.0) * common::kPi / 180.0, c = std::cos(tilt), s = std::sin(tilt);
        // Columns: images of the prototype x, y, z axes, then the translation.
        const double m[12] = {1, 0, 0,  0, -s, -c,  0, c, -s,
                              (i - 0.5 * (count - 1)) * 1.2 * diameter, ((i % 3) - 1) * 0.6 * diameter, 0};
        in.prototype_ids.push_back(uint32_t(i));
        for (double v : m) in.transforms.push_back(float(v));
    }
    return in;
}
}  // namespace

Generator make_flakes() {
    Generator g;
    g.id = "flakes";
    g.doc = "Procedural snow crystals (Reiter's hexagonal automaton on a 12-fold symmetric wedge): N deterministic "
            "variations of one flake as watertight ice prototypes of physical size, plus an image of each crystal.";
    g.flags = 0;
    g.params = flake_params(1, 0.003);
    ParamDef arrange;
    arrange.name = "arrange";
    arrange.type = SNOWFX_PARAM_BOOL;
    arrange.doc = "Also emit one instance per prototype, flat in a staggered row along X (a close-up layout).";
    g.params.push_back(arrange);
    g.run = [](const Context& ctx, const Params& p, Output& out) {
        const FlakeSettings s = flake_settings(p, ctx.seed());
        append_flake_prototypes(s, &ctx, out);
        if (p.get_bool("arrange")) out.instances.push_back(arranged_row(s.count, s.mesh.diameter));
    };
    return g;
}

namespace {
const Registrar registrar(make_flakes());
}  // namespace

}  // namespace snowfx::plugin::flakes
