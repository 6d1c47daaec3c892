// snowfx generate SCENE --export FILE.ply|obj: runs the scene's generators
// only and writes their geometry as one mesh (or their sphere points), for
// other tools.
#include "cli/signals.h"
#include "cli/support.h"
#include "host/frame_builder.h"
#include "scene/errors.h"
#include "scene/memory_limit.h"
#include "scene/mesh_io.h"

#include <cstdio>
#include <filesystem>

namespace snowfx::cli {

namespace {

const char* kUsage =
    R"(usage: snowfx generate SCENE --export FILE.ply|FILE.obj [--points FILE.ply] [--frame N] [--seed S]
                       [-D PATH=VALUE]...

Runs only the generators of SCENE (no rendering) and writes their geometry,
in world space, as one mesh: every output mesh and every instanced
prototype, merged. Binary PLY keeps the per-vertex attributes (snow_depth
...; vertices of outputs without an attribute get 0); OBJ keeps positions,
normals and uvs. Sphere points (e.g. grains with output "points") go to a
binary PLY of one vertex element, x y z radius, and no faces: to --points
FILE.ply, or to --export FILE.ply when the generators made no mesh.

options:
  --export FILE   output file (.ply or .obj), written via a temporary file
  --points FILE   the sphere points' output file (.ply)
  --frame N       frame whose time animated generators use (default: the
                  scene's first frame)
  --seed S        the generators' seed (overrides their "seed" and render/seed)
  -D PATH=VALUE   override a scene value (see snowfx render --help)
  --memory-limit GB, --allow-plugin-paths   as for snowfx render

SIGINT/SIGTERM stop the generators (exit 128+signal); nothing is written.
Exit codes: 0 ok, 2 usage, 3 scene/input (a parameter the generator
rejects names its /generators/N/params/NAME), 4 output, 5 plugin error.
)";

// Appends `m` transformed by `xf` to `out`, keeping attribute columns aligned.
void append(TriangleMesh& out, const TriangleMesh& m, const glm::mat4& xf) {
    size_t base = out.positions.size(), n = m.positions.size();
    glm::mat3 nxf = glm::transpose(glm::inverse(glm::mat3(xf)));
    bool normals = m.normals.size() == n;
    if (!out.normals.empty() || (normals && base == 0)) out.normals.resize(base, glm::vec3(0, 1, 0));
    for (size_t i = 0; i < n; ++i) {
        out.positions.push_back(glm::vec3(xf * glm::vec4(m.positions[i], 1.0f)));
        if (base == 0 || !out.normals.empty())
            if (normals) out.normals.push_back(glm::normalize(nxf * m.normals[i]));
    }
    if (!out.normals.empty() && out.normals.size() != out.positions.size()) out.normals.clear();  // mixed: drop
    for (auto& a : m.attributes) {
        VertexAttribute* dst = nullptr;
        for (auto& d : out.attributes)
            if (d.name == a.name && d.components == a.components) dst = &d;
        if (!dst) {
            out.attributes.push_back({a.name, a.components, std::vector<float>(base * a.components, 0.0f)});
            dst = &out.attributes.back();
        }
        dst->data.insert(dst->data.end(), a.data.begin(), a.data.end());
    }
    for (auto& d : out.attributes) d.data.resize(out.positions.size() * d.components, 0.0f);
    for (uint32_t idx : m.indices) out.indices.push_back(uint32_t(base) + idx);
}

// Every sphere point as a vertex with a "radius" attribute (no faces).
TriangleMesh sphere_points(const FrameGeometry& g) {
    TriangleMesh p;
    p.name = "points";
    VertexAttribute radius{"radius", 1, {}};
    for (auto& s : g.spheres)
        for (auto& q : s.xyzr) p.positions.emplace_back(q), radius.data.push_back(q.w);
    p.attributes.push_back(std::move(radius));
    return p;
}

void write_exported(const TriangleMesh& m, const std::string& path) {
    auto parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    write_mesh(m, path);
    std::printf("wrote %s\n", path.c_str());
}

int run(const std::vector<std::string>& args) {
    return run_reporting_errors("generate", [&] {
        ArgReader r("generate", args);
        std::vector<Override> overrides;
        std::vector<std::string> positional;
        std::string export_path, points_path;
        std::optional<int> frame;
        std::optional<uint64_t> seed;
        SceneOptions scene_options;
        scene_options.film = false;
        while (!r.done()) {
            std::string a = r.next();
            if (take_override(r, a, overrides)) continue;
            if (take_scene_option(r, a, std::nullopt, scene_options)) continue;
            if (a == "--export" || a == "-o") export_path = r.value(a);
            else if (a == "--points") points_path = r.value(a);
            else if (a == "--frame") frame = r.int_value(a, -1000000, 1000000);
            else if (a == "--seed") seed = uint64_t(r.int_value(a, 0, 2147483647));
            else if (!a.empty() && a[0] == '-') r.fail("unknown option " + a);
            else positional.push_back(a);
        }
        if (positional.size() != 1) r.fail(positional.empty() ? "missing SCENE" : "expected one SCENE");
        if (export_path.empty() && points_path.empty()) r.fail("missing --export FILE.ply|FILE.obj");
        std::string ext = std::filesystem::path(export_path).extension().string();
        if (!export_path.empty() && ext != ".ply" && ext != ".obj")
            r.fail("--export expects a .ply or .obj file, got \"" + export_path + "\"");
        if (!points_path.empty() && std::filesystem::path(points_path).extension() != ".ply")
            r.fail("--points expects a .ply file, got \"" + points_path + "\"");

        const std::atomic<bool>& cancel = install_cancel_handlers();
        host::PluginRegistry plugins(scene_options.allow_plugin_paths);
        Scene scene = load_cli_scene(positional[0], overrides, plugins, scene_options);
        if (seed) for (GeneratorDesc& g : scene.generators) g.seed = *seed;
        if (scene.generators.empty()) throw InputError(positional[0] + ": /generators: the scene has no generators to run");
        host::HostServices services;
        services.cancel = &cancel;
        services.memory_limit = memory_limit_bytes(scene.render.memory_limit_gb);
        host::FrameBuilder builder(scene, plugins, services);
        FrameGeometry g;
        try {
            g = builder.generated(frame ? *frame : scene.render.frame_start);
        } catch (const host::GeneratorCancelled&) {
            const int sig = cancel_signal() ? cancel_signal() : 15;
            std::fprintf(stderr, "snowfx generate: stopped by signal %d while the generators ran; %s not written\n", sig,
                         export_path.c_str());
            return 128 + sig;
        }
        if (cancel.load()) {  // a signal as the last generator finished: still stopped, nothing written
            const int sig = cancel_signal() ? cancel_signal() : 15;
            std::fprintf(stderr, "snowfx generate: stopped by signal %d; %s not written\n", sig, export_path.c_str());
            return 128 + sig;
        }
        // The merged mesh copies every instanced prototype: estimate it (and its
        // file bytes, built in memory) before copying anything.
        double vertices = 0, triangles = 0;
        for (auto& m : g.meshes) vertices += double(m.mesh->positions.size()), triangles += double(m.mesh->triangle_count());
        for (auto& set : g.instances)
            for (uint32_t id : set.prototype_ids)
                vertices += double(set.prototypes[id].mesh->positions.size()),
                    triangles += double(set.prototypes[id].mesh->triangle_count());
        check_memory(scene.path, "/generators",
                     "exporting " + std::to_string(uint64_t(triangles)) + " triangles (instances merged)",
                     2 * (vertices * 40 + triangles * 12), memory_limit_bytes(scene.render.memory_limit_gb));
        TriangleMesh merged;
        merged.name = "snow";
        for (auto& m : g.meshes) append(merged, *m.mesh, m.placement.xf);
        for (auto& set : g.instances)
            for (size_t i = 0; i < set.prototype_ids.size(); ++i)
                append(merged, *set.prototypes[set.prototype_ids[i]].mesh, set.transforms[i * set.motion_steps]);
        TriangleMesh points = sphere_points(g);
        // Without a mesh, --export FILE.ply takes the points.
        if (points_path.empty() && merged.indices.empty() && !points.positions.empty()) {
            if (ext != ".ply")
                throw InputError(export_path + ": the generators made sphere points only: export them as .ply (x y z "
                                 "radius)");
            points_path = export_path;
            export_path.clear();
        }
        if (!points_path.empty() && points.positions.empty())
            throw InputError(points_path + ": the generators made no sphere points (grains: set output \"points\")");
        if (!export_path.empty()) {
            if (!points.positions.empty() && points_path.empty())
                std::fprintf(stderr, "snowfx generate: %zu sphere points not in %s (add --points FILE.ply)\n",
                             points.positions.size(), export_path.c_str());
            write_exported(merged, export_path);
            std::fprintf(stderr, "snowfx generate: %zu vertices, %zu triangles\n", merged.positions.size(),
                         merged.triangle_count());
        }
        if (!points_path.empty()) {
            write_exported(points, points_path);
            std::fprintf(stderr, "snowfx generate: %zu sphere points\n", points.positions.size());
        }
        return int(kExitOk);
    });
}

const CommandRegistrar reg({"generate", "run the generators only and export their geometry (PLY/OBJ)", kUsage, &run});

}  // namespace
}  // namespace snowfx::cli
