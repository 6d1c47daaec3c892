// A snowfall generator run from named parameters (the tests' fixture): set
// values by name, then run() with a seed at `time` with `shutter`.
#pragma once

#include "abi/generator.h"
#include "snowfall/snowfall_generator.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace snowfx::plugin::test {

struct SnowfallRun {
    std::vector<snowfx_param_value> values;
    std::vector<std::string> names, strings;
    double time = 0, shutter = 1.0 / 48;
    void set(const std::string& n, double v) { add(n, SNOWFX_PARAM_FLOAT, v, v, v, ""); }
    void set3(const std::string& n, double x, double y, double z) { add(n, SNOWFX_PARAM_VEC3, x, y, z, ""); }
    void set_enum(const std::string& n, const std::string& s) { add(n, SNOWFX_PARAM_ENUM, 0, 0, 0, s); }
    void add(const std::string& n, snowfx_param_type type, double x, double y, double z, const std::string& s) {
        names.push_back(n);
        strings.push_back(s);
        snowfx_param_value pv{};
        pv.struct_size = sizeof pv;
        pv.type = type;
        pv.number[0] = x; pv.number[1] = y; pv.number[2] = z;
        values.push_back(pv);
    }
    Output run(uint64_t seed) {
        // Names and strings are pointed at only now: the vectors may have moved.
        for (size_t i = 0; i < values.size(); ++i) {
            values[i].name = names[i].c_str();
            values[i].string = values[i].type == SNOWFX_PARAM_ENUM ? strings[i].c_str() : nullptr;
        }
        snowfx_generate_input in{};
        in.struct_size = sizeof in;
        in.param_count = uint32_t(values.size());
        in.params = values.data();
        in.seed = seed;
        in.time = time;
        in.shutter = shutter;
        in.fps = 24;
        in.frame = int(std::lround(time * 24));
        static const Generator g = snowfall::make_snowfall();
        Params p = Params::from_input(g.params, in);
        Context ctx(in);
        Output out;
        g.run(ctx, p, out);
        return out;
    }
};

}  // namespace snowfx::plugin::test
