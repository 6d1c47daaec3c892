/* A plugin that counts how the host calls it (tests/host: one trip per
 * generator). One static generator "count" returns one triangle per target
 * mesh; the host reads the counters through counting_calls() (dlsym). */
#include "snowfx/plugin.h"

#include <stdlib.h>
#include <string.h>

static int g_hashes, g_generates;

SNOWFX_EXPORT void counting_calls(int *hashes, int *generates) { *hashes = g_hashes, *generates = g_generates; }
SNOWFX_EXPORT void counting_reset(void) { g_hashes = g_generates = 0; }

static const snowfx_param_desc params[] = {
    {sizeof(snowfx_param_desc), "size", SNOWFX_PARAM_FLOAT, {1, 0, 0}, NULL, 0.1, 10, NULL, "m", "triangle size"}};
static const snowfx_generator_desc count = {sizeof(snowfx_generator_desc), "count", "counts its calls", 0, 1, params};
static const snowfx_generator_desc *generator(uint32_t i) { return i == 0 ? &count : NULL; }

struct snowfx_result {
    snowfx_output out;
    snowfx_mesh_out mesh;
    float positions[9];
    uint32_t indices[3];
};

static snowfx_status generate(const char *id, const snowfx_generate_input *in, snowfx_result **out) {
    (void)id;
    ++g_generates;
    struct snowfx_result *r = calloc(1, sizeof *r);
    if (!r) return SNOWFX_ERROR_OUT_OF_MEMORY;
    const float p[9] = {0, 0, 0, 1, 0, 0, 0, 0, 1};
    memcpy(r->positions, p, sizeof p);
    r->indices[0] = 0, r->indices[1] = 1, r->indices[2] = 2;
    r->mesh.struct_size = sizeof r->mesh;
    r->mesh.name = "tri";
    r->mesh.material = "snow";
    r->mesh.source_object = in->mesh_count ? (int32_t)in->meshes[0].object_id : -1;
    r->mesh.vertex_count = 3;
    r->mesh.positions = r->positions;
    r->mesh.triangle_count = 1;
    r->mesh.indices = r->indices;
    r->out.struct_size = sizeof r->out;
    r->out.mesh_count = 1;
    r->out.meshes = &r->mesh;
    *out = r;
    return SNOWFX_OK;
}
static const snowfx_output *result_output(const snowfx_result *r) { return &r->out; }
static void release(snowfx_result *r) { free(r); }
static snowfx_status output_hash(const char *id, const snowfx_generate_input *in, uint64_t *hash) {
    (void)id;
    ++g_hashes;
    uint64_t h = 1469598103934665603ull;
    for (uint32_t i = 0; i < in->param_count; ++i) h = (h ^ (uint64_t)(in->params[i].number[0] * 1e6)) * 1099511628211ull;
    *hash = h;
    return SNOWFX_OK;
}
static const char *last_error(void) { return ""; }

static const snowfx_plugin_api api = {
    sizeof(snowfx_plugin_api), SNOWFX_ABI_VERSION_MAJOR, SNOWFX_ABI_VERSION_MINOR, "counting", "1",
    1, generator, generate, result_output, release, output_hash, last_error};

SNOWFX_EXPORT snowfx_status snowfx_plugin_entry(uint32_t major, uint32_t minor, const snowfx_plugin_api **out,
                                                const char **error) {
    (void)minor;
    if (error) *error = "";
    if (major != SNOWFX_ABI_VERSION_MAJOR) {
        *out = NULL;
        return SNOWFX_ERROR_VERSION;
    }
    *out = &api;
    return SNOWFX_OK;
}
