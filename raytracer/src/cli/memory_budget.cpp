#include "cli/memory_budget.h"

#include "io/input_file.h"
#include "render/api.h"
#include "scene/memory_limit.h"
#include "scene/primitives.h"

#include <map>

namespace snowfx::cli {

namespace {

// Measured (docs/reliability.md, peak RSS over the empty process):
// parsing and loading a scene takes 17-33 bytes per byte of text (nlohmann's
// DOM, then the Scene); an ASCII PLY ~5 bytes per file byte once loaded and
// in Embree's BVH (binary ~11); a triangle ~185 B with its BVH share; a
// film pixel 122 B (the film and its EXR's interleaved copy).
constexpr double kJsonPerByte = 40;
constexpr double kMeshPerFileByte = 12;
constexpr double kBytesPerTriangle = 200;

std::string describe_size(double bytes) { return format_gb(bytes); }

}  // namespace

void check_scene_text_memory(const std::string& file, uint64_t limit) {
    const uint64_t size = io::regular_file_size(file, "scene file");
    check_memory(file, "", "parsing this " + describe_size(double(size)) + " scene file", kJsonPerByte * double(size),
                 limit);
}

void check_frame_memory(const Scene& scene, bool film, bool checkpoints, uint64_t limit) {
    const std::string& file = scene.path;
    double total = 0;
    if (film) {
        const RenderSettings& r = scene.render;
        // The film, and the EXR's interleaved copy written from it (+ PNG bytes);
        // a checkpoint snapshot (or the resumed film) and its EXR copy beside them.
        const double per_pixel = 4.0 * double(render::film_channels()) * (checkpoints ? 4 : 2) + 16;
        const double bytes = double(r.width) * double(r.height) * per_pixel;
        check_memory(file, "/render/width",
                     "a " + std::to_string(r.width) + "x" + std::to_string(r.height) + " frame", bytes, limit);
        total += bytes;
    }
    std::map<std::string, bool> files_seen;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const ObjectDesc& o = scene.objects[i];
        const std::string at = "/objects/" + std::to_string(i);
        double bytes = 0;
        std::string key, what;
        if (o.kind == "mesh") {
            if (files_seen[o.file]) continue;  // loaded once, shared
            files_seen[o.file] = true;
            const double size = double(io::regular_file_size(o.file, "mesh file"));
            bytes = kMeshPerFileByte * size;
            key = at + "/file", what = "the " + describe_size(size) + " mesh " + o.file;
        } else {
            const PrimitiveSize s = primitive_size(o.kind, o.shape);
            bytes = s.vertices * (4 * s.floats_per_vertex + 8) + s.triangles * kBytesPerTriangle;
            key = at + (o.kind == "terrain" ? "/resolution" : o.kind == "box" ? "" : "/segments");
            what = "a " + o.kind + " of " + std::to_string(uint64_t(s.triangles)) + " triangles";
        }
        check_memory(file, key, what, bytes, limit);
        total += bytes;
    }
    check_memory(file, "", "the frame (film and objects, before the generators' snow)", total, limit);
}

}  // namespace snowfx::cli
