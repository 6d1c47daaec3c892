// snowfx schema: the parameter tables of scene materials, lights and
// procedural objects (the tables the scene loader validates against).
#include "cli/param_print.h"
#include "cli/support.h"
#include "render/api.h"
#include "scene/primitives.h"

#include <cstdio>

namespace snowfx::cli {

namespace {

const char* kUsage =
    R"(usage: snowfx schema [materials|lights|objects]

Prints the parameter tables of the scene file's material types
(/materials/NAME: {"type": ..., params}), light types (/lights/N) and
procedural object types (/objects/N: {"type": ..., params, "transform",
"material"}). Generator parameters: snowfx generators.
)";

int run(const std::vector<std::string>& args) {
    return run_reporting_errors("schema", [&] {
        ArgReader r("schema", args);
        std::string which = r.done() ? "" : r.next();
        if (!r.done() || (which != "" && which != "materials" && which != "lights" && which != "objects"))
            r.fail("expected materials, lights or objects");
        if (which.empty() || which == "materials")
            for (auto& t : render::material_types()) {
                std::printf("material %s\n", t.c_str());
                print_param_table(stdout, *render::material_params(t));
                std::printf("\n");
            }
        if (which.empty() || which == "lights")
            for (auto& t : render::light_types()) {
                std::printf("light %s\n", t.c_str());
                print_param_table(stdout, *render::light_params(t));
                std::printf("\n");
            }
        if (which.empty() || which == "objects")
            for (auto& t : primitive_kinds()) {
                std::printf("object %s\n", t.c_str());
                print_param_table(stdout, *primitive_params(t));
                std::printf("\n");
            }
        return int(kExitOk);
    });
}

const CommandRegistrar reg({"schema", "print the parameter tables of materials, lights and objects", kUsage, &run});

}  // namespace
}  // namespace snowfx::cli
