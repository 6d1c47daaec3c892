#include "abi/c_api.h"

#include "abi/generator.h"
#include "abi/output_hash.h"
#include "abi/output_store.h"

#include <cstddef>
#include <cstring>
#include <new>

namespace snowfx::plugin {
namespace {

thread_local std::string t_last_error;

snowfx_status fail(snowfx_status s, std::string msg) {
    t_last_error = std::move(msg);
    return s;
}

// The published schema: C views of every generator's parameter table.
struct Schema {
    std::vector<std::vector<snowfx_param_desc>> params;
    std::vector<snowfx_generator_desc> generators;
    Schema() {
        const auto& gens = generators_list();
        params.resize(gens.size());
        for (size_t i = 0; i < gens.size(); ++i) {
            for (const ParamDef& d : gens[i].params) {
                snowfx_param_desc p{};
                p.struct_size = sizeof(snowfx_param_desc);
                p.name = d.name.c_str();
                p.type = d.type;
                for (int k = 0; k < 3; ++k) p.default_number[k] = d.default_number[k];
                bool has_string = d.type == SNOWFX_PARAM_ENUM || d.type == SNOWFX_PARAM_STRING;
                p.default_string = has_string ? d.default_string.c_str() : nullptr;
                p.min_value = d.min_value;
                p.max_value = d.max_value;
                p.enum_values = d.type == SNOWFX_PARAM_ENUM ? d.enum_values.c_str() : nullptr;
                p.unit = d.unit.c_str();
                p.doc = d.doc.c_str();
                params[i].push_back(p);
            }
        }
        for (size_t i = 0; i < gens.size(); ++i) {
            snowfx_generator_desc g{};
            g.struct_size = sizeof(snowfx_generator_desc);
            g.id = gens[i].id.c_str();
            g.doc = gens[i].doc.c_str();
            g.flags = gens[i].flags;
            g.param_count = static_cast<uint32_t>(params[i].size());
            g.params = params[i].empty() ? nullptr : params[i].data();
            generators.push_back(g);
        }
    }
    static const std::vector<Generator>& generators_list() { return snowfx::plugin::generators(); }
};

const Schema& schema() {
    static const Schema s;
    return s;
}

// The host's input rewritten in this plugin's struct layouts. Arrays of
// structs are read with the host's stride (its struct_size), so a host built
// against a newer minor version (larger structs) works; an older, smaller
// layout than ABI 1.0 is refused.
struct NormalizedInput {
    snowfx_generate_input in{};
    std::vector<snowfx_mesh_in> meshes;
    std::vector<snowfx_param_value> params;
};

template <class T>
std::vector<T> copy_array(const T* first, uint32_t count, const char* what) {
    std::vector<T> out(count);
    if (count == 0) return out;
    if (!first) throw InvalidArgument(std::string(what) + ": count > 0 but the pointer is NULL");
    const uint32_t stride = first->struct_size;
    if (stride < sizeof(T))
        throw InvalidArgument(std::string(what) + "[0].struct_size: " + std::to_string(stride) +
                              " is smaller than ABI 1.0's " + std::to_string(sizeof(T)));
    auto base = reinterpret_cast<const unsigned char*>(first);
    for (uint32_t i = 0; i < count; ++i) {
        std::memcpy(&out[i], base + size_t(i) * stride, sizeof(T));
        if (out[i].struct_size != stride)
            throw InvalidArgument(std::string(what) + "[" + std::to_string(i) + "].struct_size differs from [0]");
    }
    return out;
}

void normalize(const snowfx_generate_input* in, NormalizedInput& n) {
    if (!in) throw InvalidArgument("input: NULL");
    if (in->struct_size < sizeof(snowfx_generate_input))
        throw InvalidArgument("input.struct_size: " + std::to_string(in->struct_size) +
                              " is smaller than ABI 1.0's " + std::to_string(sizeof(snowfx_generate_input)));
    n.in = *in;
    n.meshes = copy_array(in->meshes, in->mesh_count, "meshes");
    n.params = copy_array(in->params, in->param_count, "params");
    n.in.meshes = n.meshes.empty() ? nullptr : n.meshes.data();
    n.in.params = n.params.empty() ? nullptr : n.params.data();
    // ABI 1.0's snowfx_host ends before memory_limit (Context reads it only when present).
    if (in->host && in->host->struct_size < offsetof(snowfx_host, memory_limit))
        throw InvalidArgument("host.struct_size: smaller than ABI 1.0's");
}

// Runs `body`, turning every exception into a status and a last error.
template <class F>
snowfx_status guarded(const char* id, F&& body) {
    const std::string prefix = std::string(id ? id : "?") + ": ";
    try {
        t_last_error.clear();
        body();
        return SNOWFX_OK;
    } catch (const InvalidArgument& e) {
        return fail(SNOWFX_ERROR_INVALID_ARGUMENT, prefix + e.what());
    } catch (const Cancelled& e) {
        return fail(SNOWFX_ERROR_CANCELLED, prefix + e.what());
    } catch (const OutputFailed& e) {
        return fail(SNOWFX_ERROR_OUTPUT, prefix + e.what());
    } catch (const Unavailable& e) {
        return fail(SNOWFX_ERROR_INTERNAL, prefix + e.what());
    } catch (const std::bad_alloc&) {
        return fail(SNOWFX_ERROR_OUT_OF_MEMORY, prefix + "out of memory");
    } catch (const std::exception& e) {
        return fail(SNOWFX_ERROR_INTERNAL, prefix + "internal error: " + e.what());
    } catch (...) {
        return fail(SNOWFX_ERROR_INTERNAL, prefix + "internal error: unknown exception");
    }
}

const snowfx_generator_desc* api_generator(uint32_t index) {
    const auto& s = schema();
    return index < s.generators.size() ? &s.generators[index] : nullptr;
}

snowfx_status api_generate(const char* id, const snowfx_generate_input* in, snowfx_result** out) {
    if (out) *out = nullptr;
    if (!out) return fail(SNOWFX_ERROR_INVALID_ARGUMENT, "generate: out is NULL");
    if (!id) return fail(SNOWFX_ERROR_INVALID_ARGUMENT, "generate: generator id is NULL");
    const Generator* g = find_generator(id);
    if (!g) return fail(SNOWFX_ERROR_NOT_FOUND, std::string("generate: unknown generator '") + id + "'");
    return guarded(id, [&] {
        NormalizedInput n;
        normalize(in, n);
        Params params = Params::from_input(g->params, n.in);
        Context ctx(n.in);
        Output output;
        g->run(ctx, params, output);
        *out = make_result(std::move(output));
    });
}

const snowfx_output* api_result_output(const snowfx_result* r) { return r ? &r->view : nullptr; }

void api_release(snowfx_result* r) { delete r; }

snowfx_status api_output_hash(const char* id, const snowfx_generate_input* in, uint64_t* hash) {
    if (!hash) return fail(SNOWFX_ERROR_INVALID_ARGUMENT, "output_hash: hash is NULL");
    if (!id) return fail(SNOWFX_ERROR_INVALID_ARGUMENT, "output_hash: generator id is NULL");
    const Generator* g = find_generator(id);
    if (!g) return fail(SNOWFX_ERROR_NOT_FOUND, std::string("output_hash: unknown generator '") + id + "'");
    return guarded(id, [&] {
        NormalizedInput n;
        normalize(in, n);
        *hash = output_hash(*g, n.in);
    });
}

const char* api_last_error() { return t_last_error.c_str(); }

}  // namespace

const snowfx_plugin_api* plugin_api() {
    static const snowfx_plugin_api api = [] {
        snowfx_plugin_api a{};
        a.struct_size = sizeof(snowfx_plugin_api);
        a.abi_major = SNOWFX_ABI_VERSION_MAJOR;
        a.abi_minor = SNOWFX_ABI_VERSION_MINOR;
        a.plugin_name = "snowfx_snow";
        a.plugin_version = "0.1.0";
        a.generator_count = static_cast<uint32_t>(schema().generators.size());
        a.generator = api_generator;
        a.generate = api_generate;
        a.result_output = api_result_output;
        a.release = api_release;
        a.output_hash = api_output_hash;
        a.last_error = api_last_error;
        return a;
    }();
    return &api;
}

snowfx_status plugin_entry(uint32_t host_major, uint32_t host_minor, const snowfx_plugin_api** api,
                           const char** error) {
    thread_local std::string message;
    if (api) *api = nullptr;
    if (host_major != SNOWFX_ABI_VERSION_MAJOR) {
        message = "snowfx_snow: host ABI version " + std::to_string(host_major) + "." + std::to_string(host_minor) +
                  " is incompatible with the plugin's ABI version " + std::to_string(SNOWFX_ABI_VERSION_MAJOR) + "." +
                  std::to_string(SNOWFX_ABI_VERSION_MINOR) + " (major versions must match)";
        if (error) *error = message.c_str();
        return SNOWFX_ERROR_VERSION;
    }
    if (!api) {
        message = "snowfx_snow: api is NULL";
        if (error) *error = message.c_str();
        return SNOWFX_ERROR_INVALID_ARGUMENT;
    }
    try {
        *api = plugin_api();
    } catch (const std::exception& e) {
        message = std::string("snowfx_snow: initialisation failed: ") + e.what();
        if (error) *error = message.c_str();
        return SNOWFX_ERROR_INTERNAL;
    }
    if (error) *error = "";
    return SNOWFX_OK;
}

}  // namespace snowfx::plugin
