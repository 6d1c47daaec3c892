// Running the "grains" generator the way the plugin's C entry point does
// (parameters parsed through its table, a Context over the input), for the
// generator-level tests.
#pragma once

#include "abi/generator.h"
#include "grains/grains_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace grains_test {

using snowfx::plugin::Output;

inline snowfx_param_value num(const char* name, double v, snowfx_param_type t = SNOWFX_PARAM_FLOAT) {
    snowfx_param_value p{};
    p.struct_size = sizeof p;
    p.name = name;
    p.type = t;
    p.number[0] = v;
    return p;
}

inline snowfx_param_value text(const char* name, const char* v) {
    snowfx_param_value p{};
    p.struct_size = sizeof p;
    p.name = name;
    p.type = SNOWFX_PARAM_ENUM;
    p.string = v;
    return p;
}

struct Run {
    Output out;
    std::string error;  // empty on success; InvalidArgument's text otherwise
};

// Runs the generator on `meshes` with `params` (seed, fps fixed per test).
inline Run run_grains(const std::vector<snowfx_mesh_in>& meshes, const std::vector<snowfx_param_value>& params,
                      uint64_t seed) {
    using namespace snowfx::plugin;
    static const Generator g = snowfx::plugin::grains::make_grains_generator();
    snowfx_generate_input in{};
    in.struct_size = sizeof in;
    in.mesh_count = uint32_t(meshes.size());
    in.meshes = meshes.data();
    in.param_count = uint32_t(params.size());
    in.params = params.data();
    in.seed = seed;
    in.fps = 24;
    Run r;
    try {
        Params p = Params::from_input(g.params, in);
        Context ctx(in);
        g.run(ctx, p, r.out);
    } catch (const InvalidArgument& e) {
        r.error = e.what();
    } catch (const std::exception& e) {
        r.error = std::string("(not InvalidArgument) ") + e.what();
    }
    return r;
}

inline double stat(const Output& o, const std::string& name) {
    for (auto& s : o.stats)
        if (s.name == name) return s.value;
    ADD_FAILURE() << "no stat " << name;
    return NAN;
}

}  // namespace grains_test
