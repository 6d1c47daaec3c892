#include "cli/checkpoint.h"

#include "stats/exr_image.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

namespace snowfx::cli {
namespace {

namespace fs = std::filesystem;

// FNV-1a, 64 bit: a content fingerprint, not a security measure.
struct Fnv {
    uint64_t h = 1469598103934665603ull;
    void add(const char* p, size_t n) {
        for (size_t i = 0; i < n; ++i) h = (h ^ uint8_t(p[i])) * 1099511628211ull;
    }
    void add(const std::string& s) {
        add(s.data(), s.size());
        add("\0", 1);  // "ab"+"c" differs from "a"+"bc"
    }
    void add_file(const std::string& path) {
        add(path);
        std::ifstream in(path, std::ios::binary);
        char buf[1 << 16];
        while (in.read(buf, sizeof buf) || in.gcount() > 0) add(buf, size_t(in.gcount()));
    }
    std::string hex() const {
        char s[17];
        std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(h));
        return s;
    }
};

bool is_file(const std::string& path) {
    std::error_code ec;
    return !path.empty() && fs::is_regular_file(path, ec);
}

// Files a parameter set refers to: image textures and string values that
// name an existing file (Path parameters are resolved by the loader).
void add_referenced_files(const ParamSet& params, Fnv& h) {
    for (const auto& [name, value] : params.values()) {
        if (const auto* t = std::get_if<TextureDesc>(&value); t && t->kind == "image" && is_file(t->path))
            h.add_file(t->path);
        else if (const auto* s = std::get_if<std::string>(&value); s && is_file(*s))
            h.add_file(*s);
    }
}

// Name, size and time stamp: a rebuilt binary draws different pixels.
void add_binary(const std::string& path, Fnv& h) {
    std::error_code ec;
    h.add(path);
    h.add(std::to_string(fs::file_size(path, ec)));
    h.add(std::to_string(fs::last_write_time(path, ec).time_since_epoch().count()));
}

// EXR channels ("R", "variance.R", "checkpoint.done") back into film layers.
render::Film film_of(const stats::ExrImage& img) {
    render::Film film;
    film.width = img.width;
    film.height = img.height;
    const size_t n = img.pixel_count();
    std::map<std::string, std::vector<const std::vector<float>*>> planes;
    for (size_t c = 0; c < img.channel_names.size(); ++c) {
        const std::string& name = img.channel_names[c];
        const size_t dot = name.find('.');
        const std::string layer = dot == std::string::npos ? "beauty" : name.substr(0, dot);
        film.layers[layer].channels.push_back(dot == std::string::npos ? name : name.substr(dot + 1));
        planes[layer].push_back(&img.channels[c]);
    }
    for (auto& [name, layer] : film.layers) {
        const auto& src = planes[name];
        layer.data.resize(n * src.size());
        for (size_t i = 0; i < n; ++i)
            for (size_t c = 0; c < src.size(); ++c) layer.data[i * src.size() + c] = (*src[c])[i];
    }
    film.metadata = img.attributes;
    film.partial = true;
    return film;
}

void warn(const std::string& path, const std::string& why) {
    std::fprintf(stderr, "snowfx render: warning: %s: checkpoint ignored: %s\n", path.c_str(), why.c_str());
}

}  // namespace

std::map<std::string, std::string> render_identity(const Scene& scene, const std::vector<Override>& overrides,
                                                   host::PluginRegistry& plugins) {
    Fnv content;
    content.add_file(scene.path);
    for (const Override& o : overrides) content.add(o.path + "=" + o.value.dump());
    for (const ObjectDesc& obj : scene.objects) {
        if (is_file(obj.file)) content.add_file(obj.file);
        add_referenced_files(obj.shape, content);
    }
    for (const MaterialDesc& m : scene.materials) add_referenced_files(m.params, content);
    for (const LightDesc& l : scene.lights) add_referenced_files(l.params, content);
    for (const GeneratorDesc& g : scene.generators) add_referenced_files(g.params, content);

    Fnv build;
    std::error_code ec;
    add_binary(fs::read_symlink("/proc/self/exe", ec).string(), build);
    for (const GeneratorDesc& g : scene.generators) {
        auto plugin = plugins.get(g.plugin);
        build.add(plugin->name() + " " + plugin->version());
        add_binary(plugin->path(), build);
    }
    return {{"snowfx:scene_hash", content.hex()}, {"snowfx:build", build.hex()}};
}

CheckpointKeys checkpoint_keys(const render::FrameJob& job) {
    const RenderSettings& rs = job.scene->render;
    // Formatted as render_frame writes them.
    CheckpointKeys keys = {{"snowfx:frame", std::to_string(job.frame)},
                           {"resolution", std::to_string(rs.width) + "x" + std::to_string(rs.height)},
                           {"snowfx:spp", std::to_string(job.spp)},
                           {"snowfx:seed", std::to_string(job.seed)},
                           {"snowfx:filter", rs.filter},
                           {"snowfx:max_depth", std::to_string(rs.max_depth)}};
    for (const auto& kv : job.metadata) keys.push_back(kv);
    return keys;
}

std::optional<render::Film> load_checkpoint(const std::string& path, const CheckpointKeys& expected) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return std::nullopt;
    stats::ExrImage img;
    try {
        img = stats::read_exr(path);
    } catch (const std::exception& e) {
        warn(path, std::string("cannot be read (") + e.what() + ")");
        return std::nullopt;
    }
    if (!img.channel("checkpoint.done") || !img.channel("checkpoint.nan")) {
        warn(path, "it has no checkpoint.done/nan channels (written by an older snowfx?)");
        return std::nullopt;
    }
    for (const auto& [key, want] : expected) {
        std::string have;
        if (key == "resolution") {
            have = std::to_string(img.width) + "x" + std::to_string(img.height);
        } else {
            auto it = img.attributes.find(key);
            have = it == img.attributes.end() ? "(missing)" : it->second;
        }
        if (have != want) {
            warn(path, key + " is " + have + " in the file, " + want + " in this render");
            return std::nullopt;
        }
    }
    return film_of(img);
}

size_t done_pixels(const render::Film& checkpoint) {
    auto it = checkpoint.layers.find("checkpoint");
    if (it == checkpoint.layers.end()) return 0;
    const auto& ch = it->second.channels;
    size_t done_c = 0;
    while (done_c < ch.size() && ch[done_c] != "done") ++done_c;
    if (done_c == ch.size()) return 0;
    size_t n = 0;
    for (size_t i = done_c; i < it->second.data.size(); i += ch.size()) n += it->second.data[i] == 1.0f;
    return n;
}

}  // namespace snowfx::cli
