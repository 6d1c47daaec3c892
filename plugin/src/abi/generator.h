// The plugin's internal generator interface (C++ side of the C ABI).
//
// A generator is a parameter table plus a run function. Everything at the
// boundary — C structs, exceptions, status codes, last-error strings — is
// handled once in abi/ and plugin/entry.cpp; a generator only reads typed
// parameters and meshes, and fills an Output. It reports bad input by
// throwing snowfx::plugin::InvalidArgument naming the parameter, e.g.
//   throw InvalidArgument("depth: expected >= 0, got -0.1");
// Generators register themselves from their own .cpp file:
//   static const snowfx::plugin::Registrar reg(make_my_generator());
#pragma once

#include "snowfx/common/memory_limit.h"
#include "snowfx/common/param_rows.h"
#include "snowfx/plugin.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace snowfx::plugin {

struct InvalidArgument : std::runtime_error { using std::runtime_error::runtime_error; };
struct Cancelled : std::runtime_error { Cancelled() : std::runtime_error("cancelled by the host") {} };
// A file the generator writes (e.g. the mold's vdb_path) could not be
// written: SNOWFX_ERROR_OUTPUT. The message names the parameter first.
struct OutputFailed : std::runtime_error { using std::runtime_error::runtime_error; };
// A part of the plugin could not be loaded (e.g. snowfx_snow_vdb.so, the
// library of the OpenVDB generators): SNOWFX_ERROR_INTERNAL, message as is.
struct Unavailable : std::runtime_error { using std::runtime_error::runtime_error; };

// One parameter description (the table drives the published C schema,
// validation, defaults and the host's --help / docs).
struct ParamDef {
    std::string name;
    snowfx_param_type type = SNOWFX_PARAM_FLOAT;
    double default_number[3] = {0, 0, 0};
    std::string default_string;
    double min_value = -1e300, max_value = 1e300;
    std::string enum_values;  // "a|b|c"
    std::string unit;
    std::string doc;
};

}  // namespace snowfx::plugin

namespace snowfx::common {
template <>
struct ParamRowTypes<plugin::ParamDef> {
    using Type = snowfx_param_type;
    static constexpr Type Bool = SNOWFX_PARAM_BOOL, Float = SNOWFX_PARAM_FLOAT, Vec3 = SNOWFX_PARAM_VEC3,
                          Enum = SNOWFX_PARAM_ENUM;
};
}  // namespace snowfx::common

namespace snowfx::plugin {

// The row builders of the tables: ParamRow::number("depth", SNOWFX_PARAM_FLOAT,
// 0.1, 0, 1000, "m", "..."), ParamRow::choice(...) (snowfx/common/param_rows.h).
using ParamRow = common::ParamRows<ParamDef>;

// Validated parameter values; every parameter of the table is present.
class Params {
public:
    bool get_bool(const std::string& name) const;
    int64_t get_int(const std::string& name) const;
    double get_float(const std::string& name) const;
    glm::dvec3 get_vec3(const std::string& name) const;
    const std::string& get_string(const std::string& name) const;  // ENUM and STRING
    // Filled by abi/: validates types and ranges, fills defaults, rejects unknown names.
    static Params from_input(const std::vector<ParamDef>& table, const snowfx_generate_input& in);
    struct Value { snowfx_param_type type; double number[3]; std::string string; };
    const std::vector<std::pair<std::string, Value>>& values() const { return values_; }
private:
    std::vector<std::pair<std::string, Value>> values_;
    const Value& find(const std::string& name, snowfx_param_type type) const;
};

// An input mesh in world space (transform applied, normals recomputed if absent).
struct InputMesh {
    std::string name;
    uint32_t object_id = 0;
    uint32_t flags = 0;
    std::vector<glm::vec3> positions;  // world space
    std::vector<glm::vec3> normals;    // world space, per vertex
    std::vector<glm::vec2> uvs;        // may be empty
    std::vector<uint32_t> indices;
    struct Attribute { std::string name; uint32_t components; std::vector<float> data; };
    std::vector<Attribute> attributes;
    const Attribute* attribute(const std::string& n) const {
        for (auto& a : attributes) if (a.name == n) return &a;
        return nullptr;
    }
};

// Host services, safe to call from worker threads.
class Context {
public:
    explicit Context(const snowfx_generate_input& in);
    const snowfx_generate_input& input() const { return in_; }
    const std::vector<InputMesh>& meshes() const { return meshes_; }
    uint64_t seed() const { return in_.seed; }
    int frame() const { return in_.frame; }
    double time() const { return in_.time; }
    double shutter() const { return in_.shutter; }
    double fps() const { return in_.fps > 0 ? in_.fps : 24.0; }
    void log(snowfx_log_level level, const std::string& message) const;
    void progress(const char* stage, double fraction) const;
    // Throws Cancelled when the host asked to stop; call it in long loops.
    void check_cancel() const;
    // The memory (bytes) this run may use: the host's snowfx_host.memory_limit,
    // else default_memory_limit().
    uint64_t memory_limit() const;
private:
    const snowfx_generate_input& in_;
    std::vector<InputMesh> meshes_;
};

// Memory bounded before it is allocated (abi/memory.cpp). A generator
// estimates what a parameter will cost and calls require_memory() before
// allocating it: over the limit it throws InvalidArgument
//   "count: 1000000000 particles would need an estimated 432 GB, above the
//    memory limit of 19.9 GB (snowfx --memory-limit GB, or ...)"
// so the host reports the parameter's JSON path and exit code 3.
// `ctx` may be null (unit tests): the default limit applies.
void require_memory(const Context* ctx, const std::string& param, double bytes, const std::string& what);
// 80 % of the machine's memory (or of the cgroup's limit, when lower) and
// "19.9 GB": shared with the renderer (snowfx/common/memory_limit.h).
using common::default_memory_limit;
using common::format_gb;

// Generator outputs; owned by the plugin until the host releases them.
struct OutMesh {
    std::string name, material = "snow";
    int32_t source_object = -1;
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::vector<uint32_t> indices;
    struct Attribute { std::string name; uint32_t components = 1; std::vector<float> data; };
    std::vector<Attribute> attributes;
};
struct OutPoints { std::string name, material = "snow"; std::vector<glm::vec4> xyzr; };
struct OutInstances {
    std::string name;
    uint32_t motion_steps = 1;
    std::vector<uint32_t> prototype_ids;
    std::vector<float> transforms;  // count * motion_steps * 12, 3x4 column-major
};
struct OutImage { std::string name; uint32_t width = 0, height = 0, channels = 1; std::vector<float> pixels; };
struct OutStat { std::string name; double value = 0; std::string unit; };
// snowfx_particle_medium_out (ABI 1.1): the particles of instances[instances] as a snowfall.
struct OutParticleMedium {
    std::string name;
    uint32_t instances = 0;
    glm::vec3 particle_min{0.0f}, particle_max{0.0f}, medium_min{0.0f}, medium_max{0.0f};
    double number_density = 0;
    std::vector<float> prototype_discs;  // 4 per prototype: area, normal
    float disc_pixels = 0, medium_pixels = 0;
};

struct Output {
    std::vector<OutMesh> meshes;
    std::vector<OutPoints> points;
    std::vector<OutMesh> prototypes;
    std::vector<OutInstances> instances;
    std::vector<OutImage> images;
    std::vector<OutStat> stats;
    std::vector<OutParticleMedium> media;
};

struct Generator {
    std::string id;
    std::string doc;
    uint32_t flags = 0;  // SNOWFX_GENERATOR_ANIMATED
    std::vector<ParamDef> params;
    std::function<void(const Context&, const Params&, Output&)> run;
};

// Registry (sorted by id, so the published order is deterministic).
void register_generator(Generator g);
const std::vector<Generator>& generators();
const Generator* find_generator(const std::string& id);

struct Registrar {
    explicit Registrar(Generator g) { register_generator(std::move(g)); }
};

}  // namespace snowfx::plugin
