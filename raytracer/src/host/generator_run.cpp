#include "host/generator_run.h"

#include "scene/errors.h"
#include "scene/memory_limit.h"

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <memory>

namespace snowfx::host {

namespace {

void to_3x4(const glm::mat4& m, float out[12]) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) out[c * 3 + r] = m[c][r];
}

glm::mat4 from_3x4(const float* t) {
    glm::mat4 m(1.0f);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) m[c][r] = t[c * 3 + r];
    return m;
}

}  // namespace

// The C input structs and the storage they point into.
struct CInputs {
    std::vector<snowfx_param_value> params;
    std::vector<std::vector<snowfx_attribute>> attributes;
    std::vector<snowfx_mesh_in> meshes;
    snowfx_host host{};
    snowfx_generate_input in{};
};

namespace {

void host_log(void*, snowfx_log_level level, const char* message) {
    static const char* names[] = {"debug", "info", "warning", "error"};
    if (level == SNOWFX_LOG_DEBUG) return;
    std::fprintf(stderr, "plugin %s: %s\n", names[level <= SNOWFX_LOG_ERROR ? level : SNOWFX_LOG_ERROR],
                 message ? message : "");
}
void host_progress(void* user, const char* stage, double fraction) {
    auto* s = static_cast<const HostServices*>(user);
    if (s->progress) s->progress(stage ? stage : "", fraction);
}
int host_cancelled(void* user) {
    auto* s = static_cast<const HostServices*>(user);
    return s->cancel && s->cancel->load() ? 1 : 0;
}

std::unique_ptr<CInputs> make_inputs(const GeneratorInfo& info, const GeneratorDesc& g,
                                     const std::vector<GeneratorMesh>& meshes, const GeneratorTime& time,
                                     const HostServices& services) {
    auto c = std::make_unique<CInputs>();
    for (const ParamSpec& s : info.params) {
        snowfx_param_value v{};
        v.struct_size = sizeof v;
        v.name = s.name.c_str();
        switch (s.type) {
        case ParamType::Bool: v.type = SNOWFX_PARAM_BOOL; v.number[0] = g.params.get_bool(s.name) ? 1 : 0; break;
        case ParamType::Int: v.type = SNOWFX_PARAM_INT; v.number[0] = double(g.params.get_int(s.name)); break;
        case ParamType::Float: v.type = SNOWFX_PARAM_FLOAT; v.number[0] = g.params.get_float(s.name); break;
        case ParamType::Vec3: {
            v.type = SNOWFX_PARAM_VEC3;
            glm::dvec3 x = g.params.get_vec3(s.name);
            v.number[0] = x.x, v.number[1] = x.y, v.number[2] = x.z;
            break;
        }
        case ParamType::Enum: v.type = SNOWFX_PARAM_ENUM; v.string = g.params.get_string(s.name).c_str(); break;
        default: v.type = SNOWFX_PARAM_STRING; v.string = g.params.get_string(s.name).c_str(); break;
        }
        c->params.push_back(v);
    }
    c->attributes.resize(meshes.size());
    for (size_t i = 0; i < meshes.size(); ++i) {
        const MeshObject& o = *meshes[i].object;
        const TriangleMesh& m = *o.mesh;
        if (!meshes[i].mask_attribute.empty()) {
            const VertexAttribute* a = m.attribute(meshes[i].mask_attribute);
            if (!a || a->components != 1)
                throw PluginError("generator " + g.name + ": object " + o.name + " has no 1-component vertex attribute \"" +
                                  meshes[i].mask_attribute + "\" for its mask_attribute");
            snowfx_attribute ca{};
            ca.struct_size = sizeof ca;
            ca.name = "mask";
            ca.components = 1;
            ca.data = a->data.data();
            c->attributes[i].push_back(ca);
        }
        snowfx_mesh_in mi{};
        mi.struct_size = sizeof mi;
        mi.name = o.name.c_str();
        mi.object_id = o.object_id;
        mi.flags = meshes[i].flags;
        to_3x4(o.placement.xf, mi.transform);
        mi.vertex_count = uint32_t(m.positions.size());
        mi.positions = &m.positions[0].x;
        mi.normals = m.normals.size() == m.positions.size() && !m.normals.empty() ? &m.normals[0].x : nullptr;
        mi.uvs = m.uvs.size() == m.positions.size() && !m.uvs.empty() ? &m.uvs[0].x : nullptr;
        mi.triangle_count = uint32_t(m.triangle_count());
        mi.indices = m.indices.data();
        mi.attribute_count = uint32_t(c->attributes[i].size());
        mi.attributes = c->attributes[i].empty() ? nullptr : c->attributes[i].data();
        c->meshes.push_back(mi);
    }
    c->host.struct_size = sizeof c->host;
    c->host.user = const_cast<HostServices*>(&services);
    c->host.log = host_log;
    c->host.progress = host_progress;
    c->host.cancelled = host_cancelled;
    c->host.memory_limit = services.memory_limit;
    snowfx_generate_input& in = c->in;
    in.struct_size = sizeof in;
    in.mesh_count = uint32_t(c->meshes.size());
    in.meshes = c->meshes.data();
    in.param_count = uint32_t(c->params.size());
    in.params = c->params.data();
    in.seed = g.seed;  // the snow's own seed: the sampler's (--seed) leaves the geometry as it is
    in.frame = time.frame;
    in.time = time.time;
    in.shutter = time.shutter;
    in.fps = time.fps;
    in.host = &c->host;
    return c;
}

std::shared_ptr<TriangleMesh> copy_mesh(const snowfx_mesh_out& o, const std::string& where) {
    auto m = std::make_shared<TriangleMesh>();
    m->name = o.name ? o.name : "";
    size_t n = o.vertex_count;
    if (n && !o.positions) throw PluginError(where + ": a mesh without positions");
    m->positions.resize(n);
    for (size_t i = 0; i < n; ++i) m->positions[i] = {o.positions[3 * i], o.positions[3 * i + 1], o.positions[3 * i + 2]};
    if (o.normals) {
        m->normals.resize(n);
        for (size_t i = 0; i < n; ++i) m->normals[i] = {o.normals[3 * i], o.normals[3 * i + 1], o.normals[3 * i + 2]};
    }
    if (o.uvs) {
        m->uvs.resize(n);
        for (size_t i = 0; i < n; ++i) m->uvs[i] = {o.uvs[2 * i], o.uvs[2 * i + 1]};
    }
    m->indices.assign(o.indices, o.indices + size_t(o.triangle_count) * 3);
    for (uint32_t idx : m->indices)
        if (idx >= n) throw PluginError(where + ": mesh " + m->name + " has a vertex index out of range");
    for (uint32_t a = 0; a < o.attribute_count; ++a) {
        const snowfx_attribute& at = o.attributes[a];
        VertexAttribute va{at.name ? at.name : "", at.components, {}};
        va.data.assign(at.data, at.data + n * at.components);
        m->attributes.push_back(std::move(va));
    }
    return m;
}

// The output's copy here and what the renderer builds from it (Embree BVH,
// instance records), before copying: measured per triangle ~190 B, per
// instance ~670 B, per sphere ~150 B (docs/reliability.md).
void check_output_memory(const snowfx_output& out, const Scene& scene, size_t index, uint64_t limit) {
    double triangles = 0, vertices = 0, instances = 0, spheres = 0;
    auto mesh = [&](const snowfx_mesh_out& m) {
        triangles += m.triangle_count;
        vertices += double(m.vertex_count) * (1 + m.attribute_count);
    };
    for (uint32_t i = 0; i < out.mesh_count; ++i) mesh(out.meshes[i]);
    for (uint32_t i = 0; i < out.prototype_count; ++i) mesh(out.prototypes[i]);
    for (uint32_t i = 0; i < out.points_count; ++i) spheres += out.points[i].count;
    for (uint32_t i = 0; i < out.instances_count; ++i) instances += out.instances[i].count;
    const double bytes = 200 * triangles + 32 * vertices + 700 * instances + 150 * spheres;
    char what[160];
    std::snprintf(what, sizeof what, "its output (%.0f triangles, %.0f instances, %.0f spheres) in the renderer",
                  triangles, instances, spheres);
    check_memory(scene.path, "/generators/" + std::to_string(index), what, bytes,
                 limit ? limit : default_memory_limit());
}

// A failed call's status and last error as the exception of its kind. The
// plugin's messages are "GENERATOR: PARAM: what" (abi/c_api.cpp, generator.h).
[[noreturn]] void throw_status(snowfx_status st, const char* last_error, const GeneratorInfo& info,
                               const Scene& scene, size_t index, const std::string& where) {
    std::string msg = last_error && *last_error ? last_error : "failed with status " + std::to_string(int(st));
    if (st == SNOWFX_ERROR_INVALID_ARGUMENT || st == SNOWFX_ERROR_OUTPUT) {
        std::string rest = msg, json = "/generators/" + std::to_string(index);
        if (rest.rfind(info.id + ": ", 0) == 0) rest = rest.substr(info.id.size() + 2);
        const size_t colon = rest.find(": ");
        if (colon != std::string::npos)
            for (const ParamSpec& p : info.params)
                if (rest.compare(0, colon, p.name) == 0 && colon == p.name.size()) {
                    json += "/params/" + p.name;
                    rest = rest.substr(colon + 2);
                    break;
                }
        const std::string text = scene.path + ": " + json + ": " + rest;
        if (st == SNOWFX_ERROR_OUTPUT) throw OutputError(text);
        throw InputError(text);
    }
    throw PluginError(where + ": " + msg);
}

}  // namespace

GeneratorJob::GeneratorJob(std::shared_ptr<const Plugin> plugin, const GeneratorInfo& info, const Scene& scene,
                           size_t index, std::vector<MeshObject> placed, const std::vector<GeneratorMesh>& meshes,
                           const GeneratorTime& time, uint32_t object_id, const HostServices& services)
    : plugin_(std::move(plugin)), info_(info), scene_(scene), index_(index), object_id_(object_id),
      services_(services), placed_(std::move(placed)) {  // a moved vector keeps its elements where they are
    inputs_ = make_inputs(info_, scene_.generators[index_], meshes, time, services_);
}

GeneratorJob::~GeneratorJob() = default;

std::string GeneratorJob::where() const {
    const GeneratorDesc& g = scene_.generators[index_];
    return "generator " + g.name + " (" + g.generator + ")";
}

uint64_t GeneratorJob::output_hash() const {
    uint64_t h = 0;
    const std::string& id = scene_.generators[index_].generator;
    const snowfx_status st = plugin_->api().output_hash(id.c_str(), &inputs_->in, &h);
    if (st != SNOWFX_OK) throw_status(st, plugin_->api().last_error(), info_, scene_, index_, where());
    return h;
}

GeneratorRun GeneratorJob::run() const {
    const GeneratorDesc& g = scene_.generators[index_];
    const std::string where = this->where();
    const snowfx_plugin_api& api = plugin_->api();
    snowfx_result* result = nullptr;
    snowfx_status st = api.generate(g.generator.c_str(), &inputs_->in, &result);
    if (st == SNOWFX_ERROR_CANCELLED) throw GeneratorCancelled(where + ": cancelled");
    if (st != SNOWFX_OK) throw_status(st, api.last_error(), info_, scene_, index_, where);
    if (!result) throw PluginError(where + ": returned no result");
    std::unique_ptr<snowfx_result, void (*)(snowfx_result*)> owned(result, api.release);
    const snowfx_output* out = api.result_output(result);
    if (!out) throw PluginError(where + ": no output");
    check_output_memory(*out, scene_, index_, services_.memory_limit);

    auto material_for = [&](const char* suggested) {
        std::string m = !g.material.empty() ? g.material : suggested ? suggested : "";
        if (!scene_.material(m))
            throw PluginError(where + ": its output material \"" + m + "\" is not defined in the scene (add it to "
                              "/materials or set /generators/" + std::to_string(index_) + "/material)");
        return m;
    };

    GeneratorRun run;
    for (uint32_t i = 0; i < out->mesh_count; ++i) {
        const snowfx_mesh_out& o = out->meshes[i];
        MeshObject mo;
        mo.mesh = copy_mesh(o, where);
        mo.name = g.name + ":" + mo.mesh->name;
        mo.material = material_for(o.material);
        mo.object_id = object_id_;
        run.geometry.meshes.push_back(std::move(mo));
        run.mesh_sources.push_back(o.source_object);
    }
    for (uint32_t i = 0; i < out->points_count; ++i) {
        const snowfx_points_out& p = out->points[i];
        SphereSet s;
        s.name = g.name + ":" + (p.name ? p.name : "points");
        s.material = material_for(p.material);
        s.object_id = object_id_;
        s.xyzr.resize(p.count);
        for (size_t k = 0; k < p.count; ++k) s.xyzr[k] = {p.xyzr[4 * k], p.xyzr[4 * k + 1], p.xyzr[4 * k + 2], p.xyzr[4 * k + 3]};
        run.geometry.spheres.push_back(std::move(s));
    }
    std::vector<Prototype> prototypes;
    for (uint32_t i = 0; i < out->prototype_count; ++i)
        prototypes.push_back({copy_mesh(out->prototypes[i], where), material_for(out->prototypes[i].material)});
    for (uint32_t i = 0; i < out->instances_count; ++i) {
        const snowfx_instances_out& o = out->instances[i];
        InstanceSet s;
        s.name = g.name + ":" + (o.name ? o.name : "instances");
        s.prototypes = prototypes;
        s.motion_steps = std::max(1u, o.motion_steps);
        s.prototype_ids.assign(o.prototype_ids, o.prototype_ids + o.count);
        for (uint32_t id : s.prototype_ids)
            if (id >= prototypes.size()) throw PluginError(where + ": an instance names prototype " + std::to_string(id) + " of " + std::to_string(prototypes.size()));
        size_t nt = size_t(o.count) * s.motion_steps;
        s.transforms.reserve(nt);
        for (size_t k = 0; k < nt; ++k) s.transforms.push_back(from_3x4(o.transforms + 12 * k));
        s.object_id = object_id_;
        run.geometry.instances.push_back(std::move(s));
    }
    // ABI 1.1: particle media (absent from a 1.0 plugin's smaller output struct).
    const size_t media_end = offsetof(snowfx_output, media) + sizeof(out->media);
    const uint32_t media = out->struct_size >= media_end ? out->medium_count : 0;
    for (uint32_t i = 0; i < media; ++i) {
        const snowfx_particle_medium_out& o = out->media[i];
        if (o.struct_size < sizeof(snowfx_particle_medium_out))
            throw PluginError(where + ": particle medium struct too small (struct_size " + std::to_string(o.struct_size) + ")");
        if (o.instances >= out->instances_count)
            throw PluginError(where + ": particle medium names instance set " + std::to_string(o.instances) + " of " +
                              std::to_string(out->instances_count));
        if (out->prototype_count && !o.prototype_discs) throw PluginError(where + ": particle medium without prototype discs");
        ParticleMedium m;
        m.name = g.name + ":" + (o.name ? o.name : "medium");
        m.instances = o.instances;  // the caller offsets it into its frame's instance list
        for (int k = 0; k < 3; ++k) {
            m.particle_min[k] = o.particle_min[k];
            m.particle_max[k] = o.particle_max[k];
            m.medium_min[k] = o.medium_min[k];
            m.medium_max[k] = o.medium_max[k];
        }
        m.number_density = o.number_density;
        for (uint32_t k = 0; k < out->prototype_count; ++k)
            m.prototype_discs.emplace_back(o.prototype_discs[4 * k], o.prototype_discs[4 * k + 1],
                                           o.prototype_discs[4 * k + 2], o.prototype_discs[4 * k + 3]);
        m.disc_pixels = o.disc_pixels;
        m.medium_pixels = o.medium_pixels;
        if (!(m.number_density >= 0) || !std::isfinite(m.number_density))
            throw PluginError(where + ": particle medium with number density " + std::to_string(m.number_density));
        run.geometry.media.push_back(std::move(m));
    }
    for (uint32_t i = 0; i < out->stat_count; ++i) {
        const snowfx_stat& s = out->stats[i];
        run.stats.emplace_back(s.name ? s.name : "", s.value);
        std::fprintf(stderr, "%s: %s = %g %s\n", where.c_str(), s.name ? s.name : "", s.value, s.unit ? s.unit : "");
    }
    return run;
}

}  // namespace snowfx::host
