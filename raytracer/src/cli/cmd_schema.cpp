// snowfx schema: the parameter tables of scene materials, lights and
// procedural objects (the tables the scene loader validates against), as
// text or, with --markdown, as the pages docs/parameters/{materials,lights,objects}.md.
#include "cli/param_print.h"
#include "cli/support.h"
#include "render/api.h"
#include "scene/primitives.h"

#include <cstdio>
#include <functional>

namespace snowfx::cli {

namespace {

const char* kUsage =
    R"(usage: snowfx schema [materials|lights|objects] [--markdown]

Prints the parameter tables of the scene file's material types
(/materials/NAME: {"type": ..., params}), light types (/lights/N) and
procedural object types (/objects/N: {"type": ..., params, "transform",
"material"}). Generator parameters: snowfx generators.

  --markdown   print a Markdown page instead (docs/parameters/ holds one
               per kind, generated from exactly these tables)
)";

// One kind of table: its scene-file place, its types and their tables.
struct Kind {
    const char* name;     // materials | lights | objects
    const char* singular; // heading word in the text output
    const char* title;
    const char* where;    // where the parameters go in a scene file
    std::function<std::vector<std::string>()> types;
    std::function<const ParamTable*(const std::string&)> table;
};

const std::vector<Kind>& kinds() {
    static const std::vector<Kind> k = {
        {"materials", "material", "Material parameters",
         "Scene files name materials in `/materials/NAME`: `{\"type\": TYPE, PARAM: value, ...}`; objects and "
         "generators refer to them by NAME. Colours are linear Rec.709; a texture is a number, an `[r, g, b]` "
         "colour or an `{\"image\": ...}`, `{\"noise\": ...}` or `{\"attribute\": ...}` object.",
         render::material_types, render::material_params},
        {"lights", "light", "Light parameters",
         "Scene files list lights in `/lights/N`: `{\"type\": TYPE, PARAM: value, ...}`. Angles are degrees; "
         "1.0 of sun irradiance is about 100 klux, and the sky uses the same scale. Emissive materials on "
         "meshes become area lights without an entry here.",
         render::light_types, render::light_params},
        {"objects", "object", "Procedural object parameters",
         "Scene files list objects in `/objects/N`: `{\"name\": ..., \"type\": TYPE, PARAM: value, ..., "
         "\"transform\": {...}, \"material\": NAME}`; the type `mesh` reads a PLY or OBJ `file` instead. "
         "Lengths are metres, Y is up.",
         primitive_kinds, primitive_params},
    };
    return k;
}

void print_text(const Kind& k) {
    for (auto& t : k.types()) {
        std::printf("%s %s\n", k.singular, t.c_str());
        print_param_table(stdout, *k.table(t));
        std::printf("\n");
    }
}

void print_markdown(const Kind& k, bool first) {
    if (!first) std::printf("\n");
    std::printf("# %s\n\n%s\n", k.title, k.where);
    for (auto& t : k.types()) {
        std::printf("\n## `%s`\n\n", t.c_str());
        print_param_markdown(stdout, *k.table(t));
    }
}

int run(const std::vector<std::string>& args) {
    return run_reporting_errors("schema", [&] {
        ArgReader r("schema", args);
        std::string which;
        bool markdown = false;
        while (!r.done()) {
            const std::string a = r.next();
            if (a == "--markdown") markdown = true;
            else if (which.empty() && (a == "materials" || a == "lights" || a == "objects")) which = a;
            else r.fail("expected materials, lights, objects or --markdown, got " + a);
        }
        if (markdown)
            std::fputs(generated_page_note("snowfx schema" + (which.empty() ? "" : " " + which) + " --markdown").c_str(),
                       stdout);
        bool first = true;
        for (const Kind& k : kinds()) {
            if (!which.empty() && which != k.name) continue;
            if (markdown) print_markdown(k, first);
            else print_text(k);
            first = false;
        }
        return int(kExitOk);
    });
}

const CommandRegistrar reg({"schema", "print the parameter tables of materials, lights and objects", kUsage, &run});

}  // namespace
}  // namespace snowfx::cli
