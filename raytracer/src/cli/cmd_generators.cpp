// snowfx generators (alias plugin-info): every generator's parameter table,
// printed from the plugin's published schema (the table that validates scenes).
#include "cli/param_print.h"
#include "cli/support.h"

#include <cstdio>

namespace snowfx::cli {

namespace {

const char* kUsage =
    R"(usage: snowfx generators [--plugin NAME|PATH]

Prints each generator of the plugin (default: the bundled "snow" plugin)
with its parameter table: name, type, default, range, unit and
documentation. Scene files are validated against exactly this table
(/generators/N/params).
)";

int run(const std::vector<std::string>& args) {
    return run_reporting_errors("generators", [&] {
        ArgReader r("generators", args);
        std::string plugin_name = "snow";
        while (!r.done()) {
            std::string a = r.next();
            if (a == "--plugin") plugin_name = r.value(a);
            else r.fail("unknown argument " + a);
        }
        host::PluginRegistry plugins;
        auto p = plugins.get(plugin_name);
        std::printf("plugin %s %s (ABI %u.%u) from %s\n", p->name().c_str(), p->version().c_str(), p->api().abi_major,
                    p->api().abi_minor, p->path().c_str());
        for (auto& g : p->generators()) {
            std::printf("\ngenerator %s%s\n  %s\n\n", g.id.c_str(), g.animated() ? " (animated: runs every frame)" : "",
                        g.doc.c_str());
            print_param_table(stdout, g.params);
        }
        return int(kExitOk);
    });
}

const CommandRegistrar reg({"generators", "list the plugin's generators and their parameter tables", kUsage, &run});
const CommandRegistrar alias({"plugin-info", "same as: snowfx generators", kUsage, &run});

}  // namespace
}  // namespace snowfx::cli
