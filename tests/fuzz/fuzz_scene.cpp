// Fuzz target: scene JSON through the strict parser and the whole loader
// (the renderer's material and light tables, the bundled plugin's
// generator tables), as `snowfx render` reads a scene file.
#include "fuzz_target.h"

#include "host/plugin_host.h"
#include "render/api.h"
#include "scene/errors.h"
#include "scene/scene_loader.h"

namespace {

snowfx::SceneSchemas& schemas() {
    static snowfx::host::PluginRegistry plugins;
    static snowfx::SceneSchemas s = [] {
        snowfx::SceneSchemas x;
        x.material_types = snowfx::render::material_types;
        x.material = snowfx::render::material_params;
        x.light_types = snowfx::render::light_types;
        x.light = snowfx::render::light_params;
        x.generator = [](const std::string& p, const std::string& g) -> const snowfx::ParamTable& {
            return plugins.generator_params(p, g);
        };
        x.plugin = [](const std::string& p) {
            try {
                plugins.get(p);
            } catch (const snowfx::host::PluginError& e) {
                throw snowfx::InputError(e.what());
            }
        };
        return x;
    }();
    return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        snowfx::load_scene_text(text, "fuzz.json", "", schemas());
    } catch (const snowfx::InputError&) {
    }
    return 0;
}

const std::vector<std::string>& fuzz_dictionary() {
    static const std::vector<std::string> d = {
        "\"snowfx\": 1", "\"render\"", "\"width\"", "\"height\"", "\"spp\"", "\"frames\"", "\"camera\"", "\"fov\"",
        "\"shutter\"", "\"turntable\"", "\"materials\"", "\"lights\"", "\"objects\"", "\"generators\"", "\"type\"",
        "\"mesh\"", "\"file\"", "\"plane\"", "\"sphere\"", "\"terrain\"", "\"box\"", "\"cylinder\"", "\"transform\"",
        "\"scale\"", "\"rotate\"", "\"material\"", "\"diffuse\"", "\"snow\"", "\"color\"", "\"image\"", "\"noise\"",
        "\"attribute\"", "\"sky\"", "\"sun\"", "\"environment\"", "\"generator\"", "\"plugin\"", "\"params\"",
        "\"cover\"", "\"mold\"", "\"snowfall\"", "\"accumulation\"", "\"grains\"", "\"flakes\"", "\"targets\"",
        "\"*\"", "\"memory_limit_gb\"", "\"view\"", "1e400", "-1e400", "1e308", "-0", "0.5", "4294967296",
        "18446744073709551616", "9223372036854775808", "-9223372036854775809", "1e-400", "NaN", "null", "true",
        "false", "[]", "{}", "[0, 0, 0]", "\"\"", "\"\\u0000\"", "\"/\"", "\"~1\"", "\"\\ud800\""};
    return d;
}
