#include "scene/scene_loader.h"

#include "io/input_file.h"
#include "scene/param_reader.h"
#include "scene/primitives.h"

#include <glm/gtc/constants.hpp>
#include <filesystem>
#include <set>
#include <sstream>

namespace snowfx {

namespace {

constexpr double kInf = 1e300;
constexpr int kSceneVersion = 1;

double radians(double deg) { return deg * glm::pi<double>() / 180.0; }

std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
}

struct Loader {
    const JsonSource& src;
    std::string base_dir;
    const SceneSchemas& schemas;
    Scene scene;

    void render(const json& j) {
        ObjectReader r(src, j, "/render");
        RenderSettings& s = scene.render;
        s.width = int(r.integer("width", s.width, 1, 65536));
        s.height = int(r.integer("height", s.height, 1, 65536));
        s.spp = int(r.integer("spp", s.spp, 1, 1 << 24));
        s.seed = uint64_t(r.integer("seed", int64_t(s.seed), 0, INT64_MAX));
        s.output = r.string("output", s.output);
        if (s.output.empty()) src.fail(r.path_of("output"), "expected an output file pattern, got an empty string");
        s.max_depth = int(r.integer("max_depth", s.max_depth, 0, 1024));
        s.filter = r.choice("filter", s.filter, {"box", "gaussian", "blackman_harris"});
        s.filter_radius = r.number("filter_radius", s.filter_radius, 0.5, 16);
        s.replicas = int(r.integer("replicas", s.replicas, 1, 8));
        s.exposure = r.number("exposure", s.exposure, -32, 32);
        s.view = r.string("view", s.view);
        if (const json* f = r.child("frames")) {
            std::string p = r.path_of("frames");
            if (!f->is_array() || f->size() != 2)
                src.fail(p, "expected [first, last] frame numbers, got " + describe_json(*f));
            s.frame_start = int(json_integer(src, (*f)[0], join_path(p, size_t(0)), -1000000, 1000000));
            s.frame_end = int(json_integer(src, (*f)[1], join_path(p, size_t(1)), -1000000, 1000000));
            if (s.frame_end < s.frame_start)
                src.fail(p, "expected first <= last, got [" + std::to_string(s.frame_start) + ", " +
                                std::to_string(s.frame_end) + "]");
            frames_given = true;
        }
        s.fps = r.number("fps", s.fps, 1e-3, 10000);
        s.memory_limit_gb = r.number("memory_limit_gb", s.memory_limit_gb, 0, 1e6);
        r.finish();
    }
    bool frames_given = false;

    void camera(const json& j) {
        ObjectReader r(src, j, "/camera");
        CameraDesc& c = scene.camera;
        c.type = r.choice("type", c.type, {"pinhole", "thin_lens", "orthographic", "environment"});
        c.position = r.vec3("position", c.position);
        c.look_at = r.vec3("look_at", c.look_at);
        c.up = r.vec3("up", c.up);
        c.fov = radians(r.number("fov", 40.0, 1e-3, 179.0));
        c.view_height = r.number("view_height", c.view_height, 1e-9, kInf);
        c.aperture = r.number("aperture", c.aperture, 0, kInf);
        c.focus_distance = r.number("focus_distance", c.focus_distance, 0, kInf);
        if (const json* sh = r.child("shutter")) {
            std::string p = r.path_of("shutter");
            if (!sh->is_array() || sh->size() != 2)
                src.fail(p, "expected [open, close] as fractions of a frame, got " + describe_json(*sh));
            c.shutter_open = json_number(src, (*sh)[0], join_path(p, size_t(0)), 0, 1);
            c.shutter_close = json_number(src, (*sh)[1], join_path(p, size_t(1)), 0, 1);
            if (c.shutter_close < c.shutter_open) src.fail(p, "expected open <= close");
        }
        r.finish();
        glm::dvec3 dir = c.look_at - c.position;
        if (glm::length(dir) < 1e-9) src.fail("/camera/look_at", "expected a point different from the position");
        if (glm::length(c.up) < 1e-9 || glm::length(glm::cross(glm::normalize(dir), glm::normalize(c.up))) < 1e-6)
            src.fail("/camera/up", "expected a direction not parallel to the viewing direction");
        if (c.type == "thin_lens" && c.aperture <= 0)
            src.fail("/camera/aperture", "expected a lens radius > 0 for a thin_lens camera, got 0");
    }

    void turntable(const json& j) {
        ObjectReader r(src, j, "/turntable");
        TurntableDesc& t = scene.turntable;
        t.enabled = r.boolean("enabled", true);
        t.frames = int(r.integer("frames", t.frames, 1, 1000000));
        t.degrees_per_cycle = radians(r.number("degrees", 360.0, -36000, 36000));
        t.axis = r.vec3("axis", t.axis);
        if (glm::length(t.axis) < 1e-9) src.fail(r.path_of("axis"), "expected a non-zero direction");
        t.axis = glm::normalize(t.axis);
        t.pivot = r.vec3("pivot", t.pivot);
        t.target = r.string("target", t.target);
        r.finish();
    }

    void lights(const json& j) {
        if (!j.is_array()) src.fail("/lights", "expected an array of lights, got " + describe_json(j));
        for (size_t i = 0; i < j.size(); ++i) {
            ObjectReader r(src, j[i], join_path("/lights", i));
            std::vector<std::string> types = schemas.light_types ? schemas.light_types() : std::vector<std::string>{};
            LightDesc l;
            l.type = r.required_string("type");
            const ParamTable* table = schemas.light ? schemas.light(l.type) : nullptr;
            if (!table) src.fail(r.path_of("type"), "unknown light type \"" + l.type + "\" (expected one of: " + join(types) + ")");
            l.params = read_params(r, *table, base_dir);
            r.finish();
            scene.lights.push_back(std::move(l));
        }
    }

    void materials(const json& j) {
        if (!j.is_object()) src.fail("/materials", "expected an object of named materials, got " + describe_json(j));
        for (auto it = j.begin(); it != j.end(); ++it) {
            ObjectReader r(src, it.value(), join_path("/materials", it.key()));
            std::vector<std::string> types = schemas.material_types ? schemas.material_types() : std::vector<std::string>{};
            MaterialDesc m;
            m.name = it.key();
            m.type = r.required_string("type");
            const ParamTable* table = schemas.material ? schemas.material(m.type) : nullptr;
            if (!table)
                src.fail(r.path_of("type"), "unknown material type \"" + m.type + "\" (expected one of: " + join(types) + ")");
            m.params = read_params(r, *table, base_dir);
            r.finish();
            scene.materials.push_back(std::move(m));
        }
    }

    void check_material(const std::string& name, const std::string& path) {
        if (scene.material(name)) return;
        std::vector<std::string> names;
        for (auto& m : scene.materials) names.push_back(m.name);
        src.fail(path, "unknown material \"" + name + "\" (the scene defines: " + (names.empty() ? "none" : join(names)) + ")");
    }

    TransformDesc transform(const json& j, const std::string& path) {
        ObjectReader r(src, j, path);
        TransformDesc t;
        t.translate = r.vec3("translate", t.translate);
        glm::dvec3 deg = r.vec3("rotate", glm::dvec3(0));
        t.rotate = glm::dvec3(radians(deg.x), radians(deg.y), radians(deg.z));
        t.scale = r.vec3("scale", t.scale);
        for (int i = 0; i < 3; ++i)
            if (t.scale[i] == 0) src.fail(r.path_of("scale"), "expected non-zero scale factors, got 0");
        r.finish();
        return t;
    }

    void objects(const json& j) {
        if (!j.is_array()) src.fail("/objects", "expected an array of objects, got " + describe_json(j));
        std::set<std::string> names;
        std::vector<std::string> kinds = primitive_kinds();
        kinds.insert(kinds.begin(), "mesh");
        for (size_t i = 0; i < j.size(); ++i) {
            ObjectReader r(src, j[i], join_path("/objects", i));
            ObjectDesc o;
            o.object_id = uint32_t(i + 1);
            if (!r.has("type")) src.fail(r.path_of("type"), "required value missing (expected one of: " + join(kinds) + ")");
            o.kind = r.choice("type", "", kinds);
            o.name = r.string("name", o.kind + "_" + std::to_string(i));
            if (o.name.empty() || o.name == "*" || o.name == "camera")
                src.fail(r.path_of("name"), "expected a name other than \"\", \"*\" and \"camera\"");
            if (!names.insert(o.name).second) src.fail(r.path_of("name"), "duplicate object name \"" + o.name + "\"");
            if (o.kind == "mesh") {
                std::string file = r.required_string("file");
                o.file = resolve_path(base_dir, file);
                std::string ext = std::filesystem::path(o.file).extension().string();
                for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
                if (ext != ".ply" && ext != ".obj")
                    src.fail(r.path_of("file"), "expected a .ply or .obj file, got \"" + file + "\"");
                const std::string kind = io::file_kind(o.file);
                if (kind == "missing") {
                    std::string hint;
                    if (o.file.find("assets/") != std::string::npos)
                        hint = " (the scanned models are not in the repository: run scripts/fetch-assets.sh)";
                    src.fail(r.path_of("file"), "no such file: " + o.file + hint);
                }
                if (!kind.empty())  // a FIFO would block the reader, /dev/zero never end
                    src.fail(r.path_of("file"), "expected a regular mesh file, got " + kind + ": " + o.file);
            } else {
                o.shape = read_params(r, *primitive_params(o.kind), base_dir);
            }
            if (const json* t = r.child("transform")) o.transform = transform(*t, r.path_of("transform"));
            o.material = r.required_string("material");
            check_material(o.material, r.path_of("material"));
            o.visible = r.boolean("visible", true);
            o.mask_attribute = r.string("mask_attribute", "");
            r.finish();
            scene.objects.push_back(std::move(o));
        }
    }

    void check_object_names(ObjectReader& r, const std::string& key, const std::vector<std::string>& names) {
        for (size_t k = 0; k < names.size(); ++k) {
            if (names[k] == "*") continue;
            bool found = false;
            for (auto& o : scene.objects) found = found || o.name == names[k];
            if (!found) src.fail(join_path(r.path_of(key), k), "unknown object \"" + names[k] + "\"");
        }
    }

    void generators(const json& j) {
        if (!j.is_array()) src.fail("/generators", "expected an array of generators, got " + describe_json(j));
        std::set<std::string> names;
        for (size_t i = 0; i < j.size(); ++i) {
            ObjectReader r(src, j[i], join_path("/generators", i));
            GeneratorDesc g;
            g.plugin = r.string("plugin", "snow");
            if (schemas.plugin) {
                try {
                    schemas.plugin(g.plugin);
                } catch (const InputError& e) {
                    src.fail(r.path_of("plugin"), e.what());
                }
            }
            g.generator = r.required_string("generator");
            g.name = r.string("name", g.generator + "_" + std::to_string(i));
            if (!names.insert(g.name).second) src.fail(r.path_of("name"), "duplicate generator name \"" + g.name + "\"");
            const ParamTable* table = nullptr;
            try {
                if (!schemas.generator) throw InputError("no plugin host available to check generators");
                table = &schemas.generator(g.plugin, g.generator);
            } catch (const InputError& e) {
                src.fail(r.path_of("generator"), e.what());
            }
            static const json empty = json::object();
            const json* params = r.child("params");
            ObjectReader pr(src, params ? *params : empty, r.path_of("params"));
            g.params = read_params(pr, *table, base_dir);
            pr.finish();
            g.targets = r.has("targets") ? r.strings("targets") : std::vector<std::string>{"*"};
            if (g.targets.empty()) src.fail(r.path_of("targets"), "expected at least one object name (or \"*\")");
            check_object_names(r, "targets", g.targets);
            g.occluders = r.strings("occluders");
            check_object_names(r, "occluders", g.occluders);
            g.material = r.string("material", "");
            if (!g.material.empty()) check_material(g.material, r.path_of("material"));
            g.hide_targets = r.boolean("hide_targets", false);
            // Generators keep their seed when a render changes its sampling
            // seed (--seed): two renders at two seeds then differ by noise only.
            g.seed = uint64_t(r.integer("seed", int64_t(scene.render.seed), 0, INT64_MAX));
            r.finish();
            scene.generators.push_back(std::move(g));
        }
    }

    void load(const json& doc) {
        ObjectReader top(src, doc, "");
        if (!top.has("snowfx")) src.fail("/snowfx", "required value missing (expected the scene format version 1)");
        const json& v = *top.child("snowfx");
        if (!v.is_number_integer() || v.get<int64_t>() != kSceneVersion)
            src.fail("/snowfx", "unsupported scene format version " + (v.is_number() ? v.dump() : describe_json(v)) +
                                    " (this snowfx reads version 1)");
        top.string("description", "");
        if (auto* j = top.child("render")) render(*j);
        if (auto* j = top.child("camera")) camera(*j);
        if (auto* j = top.child("turntable")) turntable(*j);
        if (auto* j = top.child("materials")) materials(*j);
        if (auto* j = top.child("lights")) lights(*j);
        if (auto* j = top.child("objects")) objects(*j);
        if (auto* j = top.child("generators")) generators(*j);
        top.finish();
        if (scene.objects.empty()) src.fail("/objects", "expected at least one object");

        TurntableDesc& t = scene.turntable;
        if (t.enabled) {
            bool found = t.target == "camera";
            for (auto& o : scene.objects) found = found || o.name == t.target;
            if (!found) src.fail("/turntable/target", "expected \"camera\" or an object name, got \"" + t.target + "\"");
            // A turntable without an explicit range renders exactly one cycle.
            if (!frames_given) scene.render.frame_end = scene.render.frame_start + t.frames - 1;
        }
    }
};

}  // namespace

Scene load_scene_text(const std::string& text, const std::string& file, const std::string& base_dir,
                      const SceneSchemas& schemas, const std::vector<Override>& overrides) {
    JsonSource src{file};
    json doc = parse_json_strict(text, file);
    apply_overrides(doc, overrides);
    Loader l{src, base_dir, schemas, {}};
    l.scene.path = file;
    l.load(doc);
    return std::move(l.scene);
}

Scene load_scene(const std::string& file, const SceneSchemas& schemas, const std::vector<Override>& overrides) {
    const std::string text = io::read_regular_file(file, "scene file");  // a directory or FIFO: one clear line
    std::string dir = std::filesystem::path(file).parent_path().string();
    return load_scene_text(text, file, dir, schemas, overrides);
}

}  // namespace snowfx
