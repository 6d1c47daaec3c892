// snowfx generators (alias plugin-info): every generator's parameter table,
// printed from the plugin's published schema (the table that validates
// scenes), as text or, with --markdown, as the page docs/parameters/generators.md.
#include "cli/param_print.h"
#include "cli/support.h"

#include <cstdio>

namespace snowfx::cli {

namespace {

const char* kUsage =
    R"(usage: snowfx generators [--plugin NAME|PATH] [--markdown]

Prints each generator of the plugin (default: the bundled "snow" plugin)
with its parameter table: name, type, default, range, unit and
documentation. Scene files are validated against exactly this table
(/generators/N/params).

  --markdown   print a Markdown page instead (docs/parameters/generators.md
               is generated from exactly these tables)
)";

void print_text(const host::Plugin& p) {
    std::printf("plugin %s %s (ABI %u.%u) from %s\n", p.name().c_str(), p.version().c_str(), p.api().abi_major,
                p.api().abi_minor, p.path().c_str());
    for (auto& g : p.generators()) {
        std::printf("\ngenerator %s%s\n  %s\n\n", g.id.c_str(), g.animated() ? " (animated: runs every frame)" : "",
                    g.doc.c_str());
        print_param_table(stdout, g.params);
    }
}

// No path (it depends on the checkout): the page must not change with it.
void print_markdown(const host::Plugin& p, const std::string& command) {
    std::fputs(generated_page_note(command).c_str(), stdout);
    std::printf("# Generator parameters\n\n"
                "Plugin `%s` %s (ABI %u.%u). Scene files run a generator from `/generators/N`: `{\"name\": ..., "
                "\"generator\": ID, \"targets\": [...], \"params\": {PARAM: value, ...}, \"material\": NAME}`. "
                "Lengths are metres, angles degrees; a parameter left out takes its default.\n\n",
                p.name().c_str(), p.version().c_str(), p.api().abi_major, p.api().abi_minor);
    for (auto& g : p.generators()) std::printf("- [`%s`](#%s)\n", g.id.c_str(), g.id.c_str());
    for (auto& g : p.generators()) {
        std::printf("\n## `%s`\n\n%s%s\n\n", g.id.c_str(), g.doc.c_str(),
                    g.animated() ? " Animated: it runs every frame with the frame's time." : "");
        print_param_markdown(stdout, g.params);
    }
}

int run(const std::vector<std::string>& args) {
    return run_reporting_errors("generators", [&] {
        ArgReader r("generators", args);
        std::string plugin_name = "snow";
        bool markdown = false;
        while (!r.done()) {
            std::string a = r.next();
            if (a == "--plugin") plugin_name = r.value(a);
            else if (a == "--markdown") markdown = true;
            else r.fail("unknown argument " + a);
        }
        host::PluginRegistry plugins;
        auto p = plugins.get(plugin_name);
        if (markdown)
            print_markdown(*p, "snowfx generators" + (plugin_name == "snow" ? "" : " --plugin " + plugin_name) +
                                   " --markdown");
        else
            print_text(*p);
        return int(kExitOk);
    });
}

const CommandRegistrar reg({"generators", "list the plugin's generators and their parameter tables", kUsage, &run});
const CommandRegistrar alias({"plugin-info", "same as: snowfx generators", kUsage, &run});

}  // namespace
}  // namespace snowfx::cli
