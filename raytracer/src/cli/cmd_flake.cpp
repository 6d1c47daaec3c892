// snowfx flake: grows a procedural snow crystal (or N variations of one)
// with the snow plugin's "flakes" generator — through the C ABI only, via the
// host's plugin loader — and writes its image (a contact sheet for N > 1)
// and its closed ice mesh. Part of the snowfx executable itself, not of the
// command module (command_module.h): a PNG goes through libpng, so the
// command never loads OpenImageIO; other formats go through the module.
#include "cli/command_module.h"
#include "cli/support.h"
#include "host/plugin_host.h"
#include "io/png_output.h"
#include "scene/errors.h"
#include "scene/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

namespace snowfx::cli {

namespace {

const char* kUsage =
    R"(usage: snowfx flake [options] [-o IMAGE.png] [--mesh FILE.ply|FILE.obj]

Grows a snow crystal with Reiter's hexagonal automaton (the snow plugin's
"flakes" generator) and writes an image of it and its 3D ice mesh.
With --variations N > 1, grows N deterministic variations of the flake
(variation 0 = the given parameters) and writes a contact sheet (row-major,
ceil(sqrt(N)) columns) and all meshes laid out on the same grid.

options:
  --alpha A         diffusion rate (default 1; > 8/3 is rejected, > 2 warns)
  --beta B          background vapour (default 0.4)
  --gamma G         added vapour per step (default 0.001)
  --radius R        growth domain radius in cells (default 200)
  --noise N         background noise amplitude (default 0)
  --gamma-jitter J  relative per-step jitter of gamma (default 0)
  --seed S          random seed for noise and variations (default 1)
  --variations N    number of flakes (default 1)
  --diameter M      mesh diameter in metres (default 0.003)
  --budget T        triangle budget per flake mesh (default 4000)
  --size PX         image side per flake in pixels (default 512, 256 for sheets)
  -o FILE           image output (.png, .exr, .tif ...; default flake.png)
  --mesh FILE       mesh output (.ply or .obj); none by default
)";

struct FlakeOptions {
    std::vector<std::pair<std::string, double>> params;
    uint64_t seed = 1;
    int variations = 1;
    int size = 0;
    std::string image = "flake.png", mesh;
    double diameter = 0.003;
};

double number(ArgReader& r, const std::string& option) {
    const std::string v = r.value(option);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x)) r.fail(option + ": expected a number, got \"" + v + "\"");
    return x;
}

float srgb_encode(float x) {
    x = std::clamp(x, 0.0f, 1.0f);
    return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

// Writes linear RGB: 8-bit formats get the sRGB transfer, float formats stay linear.
void write_image(const std::string& path, int w, int h, const std::vector<float>& rgb) {
    const std::string ext = lower_extension(path);
    const bool linear = ext == ".exr" || ext == ".hdr";
    std::vector<float> px(rgb);
    if (!linear) {
        // Most pixels repeat the channel value of their left neighbour (the
        // uniform ground): reuse its encoding rather than call pow again.
        float in[3] = {-1, -1, -1}, out[3] = {0, 0, 0};
        for (size_t i = 0; i < px.size(); ++i) {
            float& v = px[i];
            const size_t c = i % 3;
            if (v != in[c]) {
                in[c] = v;
                out[c] = srgb_encode(v);
            }
            v = out[c];
        }
    }
    if (ext == ".png") {
        // OpenImageIO's float -> 8-bit rule, so the image is the one it wrote: round(255 v).
        std::vector<uint8_t> bytes(px.size());
        for (size_t i = 0; i < px.size(); ++i) bytes[i] = uint8_t(std::round(px[i] * 255.0f));
        io::write_png_atomic(path, w, h, 3, bytes.data());  // OutputError (exit 4) on failure
        return;
    }
    const std::string error = command_module().write_image(path, w, h, 3, px.data(), !linear);
    if (!error.empty()) throw OutputError(error);
}

int run(const std::vector<std::string>& args) {
    return run_reporting_errors("flake", [&] {
        ArgReader r("flake", args);
        FlakeOptions o;
        std::map<std::string, double> given;
        while (!r.done()) {
            const std::string a = r.next();
            if (a == "--alpha") given["alpha"] = number(r, a);
            else if (a == "--beta") given["beta"] = number(r, a);
            else if (a == "--gamma") given["gamma"] = number(r, a);
            else if (a == "--radius") given["radius"] = r.int_value(a, 4, 1000);
            else if (a == "--noise") given["noise"] = number(r, a);
            else if (a == "--gamma-jitter") given["gamma_jitter"] = number(r, a);
            else if (a == "--seed") o.seed = uint64_t(r.int_value(a, 0, 2147483647));
            else if (a == "--variations") o.variations = r.int_value(a, 1, 256);
            else if (a == "--diameter") o.diameter = given["diameter"] = number(r, a);
            else if (a == "--budget") given["triangle_budget"] = r.int_value(a, 100, 10000000);
            else if (a == "--size") o.size = r.int_value(a, 16, 8192);
            else if (a == "-o" || a == "--output") o.image = r.value(a);
            else if (a == "--mesh") o.mesh = r.value(a);
            else r.fail("unknown option " + a);
        }
        if (!o.mesh.empty()) {
            const std::string ext = std::filesystem::path(o.mesh).extension().string();
            if (ext != ".ply" && ext != ".obj") r.fail("--mesh expects a .ply or .obj file, got \"" + o.mesh + "\"");
        }
        if (!given.count("radius")) given["radius"] = 200;
        if (o.size == 0) o.size = o.variations > 1 ? 256 : 512;
        given["flake_count"] = o.variations;
        given["image_size"] = o.size;

        auto plugin = host::Plugin::load(host::plugin_library_path("snow"));
        if (!plugin->find("flakes")) throw host::PluginError(plugin->path() + ": no generator \"flakes\"");
        std::vector<snowfx_param_value> values;
        for (auto& [name, v] : given) {
            snowfx_param_value pv{};
            pv.struct_size = sizeof pv;
            pv.name = name.c_str();
            pv.type = SNOWFX_PARAM_FLOAT;
            pv.number[0] = v;
            values.push_back(pv);
        }
        snowfx_host host{};
        host.struct_size = sizeof host;
        host.log = [](void*, snowfx_log_level level, const char* msg) {
            if (level >= SNOWFX_LOG_WARNING) std::fprintf(stderr, "snowfx flake: warning: %s\n", msg);
        };
        snowfx_generate_input in{};
        in.struct_size = sizeof in;
        in.param_count = uint32_t(values.size());
        in.params = values.data();
        in.seed = o.seed;
        in.fps = 24;
        in.host = &host;
        const snowfx_plugin_api& api = plugin->api();
        snowfx_result* result = nullptr;
        const snowfx_status st = api.generate("flakes", &in, &result);
        if (st == SNOWFX_ERROR_INVALID_ARGUMENT) throw UsageError(api.last_error());
        if (st != SNOWFX_OK) throw host::PluginError(std::string("flakes: ") + api.last_error());
        std::unique_ptr<snowfx_result, void (*)(snowfx_result*)> hold(result, api.release);
        const snowfx_output& out = *api.result_output(result);

        // Contact sheet (or the single image), ceil(sqrt(N)) columns.
        const int n = int(out.image_count), cols = int(std::ceil(std::sqrt(double(n)))), rows = (n + cols - 1) / cols;
        const int S = o.size, W = cols * S, H = rows * S;
        std::vector<float> sheet(size_t(W) * H * 3, 0.0f);
        if (n > 0)  // empty cells of the sheet take the images' background colour
            for (size_t i = 0; i < sheet.size(); ++i) sheet[i] = out.images[0].pixels[i % 3];
        for (int k = 0; k < n; ++k) {
            const snowfx_image_out& im = out.images[k];
            if (int(im.width) != S || int(im.height) != S || im.channels != 3)
                throw host::PluginError("flakes: unexpected image layout for " + std::string(im.name));
            const int ox = (k % cols) * S, oy = (k / cols) * S;
            for (int j = 0; j < S; ++j)
                std::copy(im.pixels + size_t(j) * S * 3, im.pixels + size_t(j + 1) * S * 3,
                          sheet.begin() + (size_t(oy + j) * W + ox) * 3);
        }
        write_image(o.image, W, H, sheet);
        std::printf("image %s (%dx%d, %d flake%s)\n", o.image.c_str(), W, H, n, n == 1 ? "" : "s");

        if (!o.mesh.empty()) {
            TriangleMesh all;
            all.name = "flakes";
            const float pitch = float(1.2 * o.diameter);
            for (uint32_t k = 0; k < out.prototype_count; ++k) {
                const snowfx_mesh_out& m = out.prototypes[k];
                const glm::vec3 offset((k % cols) * pitch, -float(k / cols) * pitch, 0.0f);
                const uint32_t base = uint32_t(all.positions.size());
                for (uint32_t v = 0; v < m.vertex_count; ++v)
                    all.positions.push_back(glm::vec3(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]) + offset);
                for (uint32_t i = 0; i < 3 * m.triangle_count; ++i) all.indices.push_back(base + m.indices[i]);
            }
            write_mesh(all, o.mesh);
            std::printf("mesh %s (%zu triangles, %u flake%s)\n", o.mesh.c_str(), all.triangle_count(),
                        out.prototype_count, out.prototype_count == 1 ? "" : "s");
        }
        for (uint32_t k = 0; k < out.stat_count; ++k)
            std::printf("  %s = %g %s\n", out.stats[k].name, out.stats[k].value, out.stats[k].unit ? out.stats[k].unit : "");
        return int(kExitOk);
    });
}

const CommandRegistrar reg({"flake", "grow a procedural snow crystal: image (or contact sheet) and ice mesh", kUsage, &run});

}  // namespace
}  // namespace snowfx::cli
