#include "host/frame_builder.h"

#include "host/turntable.h"
#include "scene/mesh_io.h"
#include "scene/primitives.h"

#include <cstdio>
#include <filesystem>

namespace snowfx::host {

FrameBuilder::FrameBuilder(const Scene& scene, PluginRegistry& plugins, HostServices services)
    : scene_(scene), plugins_(plugins), services_(std::move(services)), meshes_(scene.objects.size()),
      cache_(services_.cache_dir, [](const std::string& w) { std::fprintf(stderr, "warning: %s\n", w.c_str()); }),
      plugin_of_(scene.generators.size()), info_of_(scene.generators.size()) {
    const TurntableDesc& t = scene.turntable;
    if (t.enabled && t.target != "camera")
        for (auto& o : scene.objects)
            if (o.name == t.target) turntable_object_id_ = o.object_id;
}

CameraDesc FrameBuilder::camera(int frame) const { return turntable_camera(scene_, frame); }

std::shared_ptr<const TriangleMesh> FrameBuilder::object_mesh(size_t i) {
    if (meshes_[i]) return meshes_[i];
    const ObjectDesc& o = scene_.objects[i];
    if (o.kind == "mesh") {
        auto& shared = files_[o.file];
        if (!shared) shared = std::make_shared<TriangleMesh>(read_mesh(o.file));
        meshes_[i] = shared;
    } else {
        auto m = std::make_shared<TriangleMesh>(make_primitive(o.kind, o.shape));
        m->name = o.name;
        meshes_[i] = m;
    }
    return meshes_[i];
}

Placement FrameBuilder::turntable_placement(const glm::mat4& xf, int frame) const {
    const TurntableDesc& t = scene_.turntable;
    const CameraDesc& c = scene_.camera;
    int start = scene_.render.frame_start;
    Placement p;
    p.xf = glm::mat4(turntable_rotation(t, turntable_angle(t, start, frame, c.shutter_open))) * xf;
    if (c.shutter_close > c.shutter_open) {  // two motion samples over the shutter
        p.motion.push_back(p.xf);
        p.motion.push_back(glm::mat4(turntable_rotation(t, turntable_angle(t, start, frame, c.shutter_close))) * xf);
    }
    return p;
}

std::vector<MeshObject> FrameBuilder::place_objects(int frame, bool rest_pose) {
    std::vector<MeshObject> out;
    for (size_t i = 0; i < scene_.objects.size(); ++i) {
        const ObjectDesc& o = scene_.objects[i];
        MeshObject m;
        m.name = o.name;
        m.mesh = object_mesh(i);
        m.material = o.material;
        m.object_id = o.object_id;
        m.visible = o.visible;
        m.placement.xf = o.transform.matrix();
        if (!rest_pose && o.object_id == turntable_object_id_) m.placement = turntable_placement(m.placement.xf, frame);
        out.push_back(std::move(m));
    }
    return out;
}

std::vector<GeneratorMesh> FrameBuilder::generator_inputs(size_t g, const std::vector<MeshObject>& placed) const {
    const GeneratorDesc& gd = scene_.generators[g];
    auto named = [](const std::vector<std::string>& names, const std::string& n) {
        for (auto& x : names)
            if (x == "*" || x == n) return true;
        return false;
    };
    std::vector<GeneratorMesh> in;
    for (size_t i = 0; i < placed.size(); ++i) {
        const ObjectDesc& o = scene_.objects[i];
        uint32_t flags = 0;
        if (named(gd.targets, o.name)) flags |= SNOWFX_MESH_TARGET;
        if (gd.occluders.empty() ? o.visible : named(gd.occluders, o.name)) flags |= SNOWFX_MESH_OCCLUDER;
        if (flags) in.push_back({&placed[i], flags, o.mask_attribute});
    }
    return in;
}

GeneratorTime FrameBuilder::time_of(int frame) const {
    GeneratorTime t;
    t.frame = frame;
    t.fps = scene_.render.fps;
    t.time = (frame - scene_.render.frame_start + scene_.camera.shutter_open) / t.fps;
    t.shutter = (scene_.camera.shutter_close - scene_.camera.shutter_open) / t.fps;
    return t;
}

const GeneratorInfo& FrameBuilder::info(size_t g) {
    if (info_of_[g]) return *info_of_[g];
    const GeneratorDesc& gd = scene_.generators[g];
    plugin_of_[g] = plugins_.get(gd.plugin);
    info_of_[g] = plugin_of_[g]->find(gd.generator);
    if (!info_of_[g])
        throw PluginError("generator " + gd.name + ": no generator \"" + gd.generator + "\" in plugin " + gd.plugin);
    return *info_of_[g];
}

std::unique_ptr<GeneratorJob> FrameBuilder::prepare(size_t g, int frame, bool rest_pose) {
    const GeneratorInfo& entry = info(g);
    std::vector<MeshObject> placed = place_objects(frame, rest_pose);
    const std::vector<GeneratorMesh> inputs = generator_inputs(g, placed);
    return std::make_unique<GeneratorJob>(plugin_of_[g], entry, scene_, g, std::move(placed), inputs, time_of(frame),
                                          object_id_of_generator(g), services_);
}

// Static generators: computed once per process, on the rest pose. This is
// the single call site for the on-disk cache (key: the job's output_hash()).
const GeneratorRun& FrameBuilder::static_output(size_t g) {
    auto it = static_runs_.find(g);
    if (it != static_runs_.end()) return it->second;
    const std::unique_ptr<GeneratorJob> job = prepare(g, scene_.render.frame_start, true);
    if (!cache_.enabled()) return static_runs_[g] = job->run();

    const GeneratorDesc& gd = scene_.generators[g];
    const Plugin& plugin = job->plugin();
    const uint64_t h = job->output_hash();
    // The host assigns material and object id after the plugin runs, so the
    // plugin's hash does not cover them: they go into the salt.
    // The library's size and time stamp too: a rebuilt plugin with the same
    // version string must not read the old build's snow.
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(plugin.path(), ec);
    const auto stamp = std::filesystem::last_write_time(plugin.path(), ec).time_since_epoch().count();
    const std::string salt = plugin.name() + " " + plugin.version() + " " + std::to_string(bytes) + " " +
                             std::to_string(stamp) + "|" + gd.name + "|" + gd.material + "|" +
                             std::to_string(object_id_of_generator(g));
    if (auto hit = cache_.load(h, salt)) {
        std::fprintf(stderr, "generator %s: cached output %s\n", gd.name.c_str(),
                     cache_.path_of(cache_.key(h, salt)).c_str());
        return static_runs_[g] = GeneratorRun{std::move(hit->geometry), std::move(hit->mesh_sources),
                                              std::move(hit->stats)};
    }
    GeneratorRun r = job->run();
    cache_.store(h, salt, {r.geometry, r.mesh_sources, r.stats});
    return static_runs_[g] = std::move(r);
}

void FrameBuilder::add_generator(size_t g, int frame, FrameGeometry& out) {
    const bool animated = info(g).animated();
    GeneratorRun moving;
    const GeneratorRun& r = animated ? (moving = prepare(g, frame, false)->run()) : static_output(g);
    for (size_t i = 0; i < r.geometry.meshes.size(); ++i) {
        MeshObject m = r.geometry.meshes[i];
        // Snow made on the rest pose of a turntable object turns with it.
        if (!animated && turntable_object_id_ && r.mesh_sources[i] == int32_t(turntable_object_id_))
            m.placement = turntable_placement(glm::mat4(1.0f), frame);
        out.meshes.push_back(std::move(m));
    }
    out.spheres.insert(out.spheres.end(), r.geometry.spheres.begin(), r.geometry.spheres.end());
    const size_t first_instances = out.instances.size();  // media name instance sets of this run
    out.instances.insert(out.instances.end(), r.geometry.instances.begin(), r.geometry.instances.end());
    out.discs.insert(out.discs.end(), r.geometry.discs.begin(), r.geometry.discs.end());
    for (ParticleMedium m : r.geometry.media) {
        m.instances += first_instances;
        out.media.push_back(std::move(m));
    }
}

FrameGeometry FrameBuilder::build(int frame) {
    FrameGeometry f;
    f.meshes = place_objects(frame, false);
    for (const GeneratorDesc& gd : scene_.generators) {
        if (!gd.hide_targets) continue;
        for (auto& m : f.meshes)
            for (auto& t : gd.targets)
                if (t == "*" || t == m.name) m.visible = false;
    }
    for (size_t g = 0; g < scene_.generators.size(); ++g) add_generator(g, frame, f);
    return f;
}

FrameGeometry FrameBuilder::generated(int frame) {
    FrameGeometry f;
    for (size_t g = 0; g < scene_.generators.size(); ++g) add_generator(g, frame, f);
    return f;
}

}  // namespace snowfx::host
