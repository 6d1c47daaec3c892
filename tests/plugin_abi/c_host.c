/* A minimal C99 host for the snow plugin: proof that any renderer can embed
 * it through the C ABI alone. Loads the plugin given on the command line,
 * lists its generators and their parameter schemas, runs "cover" on a 4 x 4 m
 * plane, prints the outputs and releases them. Exit code 0 on success. */
#include "snowfx/plugin.h"

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>

static const char *type_name(snowfx_param_type t) {
    switch (t) {
        case SNOWFX_PARAM_BOOL: return "bool";
        case SNOWFX_PARAM_INT: return "int";
        case SNOWFX_PARAM_FLOAT: return "float";
        case SNOWFX_PARAM_VEC3: return "vec3";
        case SNOWFX_PARAM_ENUM: return "enum";
        case SNOWFX_PARAM_STRING: return "string";
    }
    return "?";
}

static void host_log(void *user, snowfx_log_level level, const char *message) {
    (void)user;
    fprintf(stderr, "plugin log [%d]: %s\n", (int)level, message);
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s PLUGIN.so\n", argv[0]);
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen failed: %s\n", dlerror());
        return 1;
    }
    snowfx_plugin_entry_fn entry;
    *(void **)(&entry) = dlsym(lib, SNOWFX_PLUGIN_ENTRY_NAME);
    if (!entry) {
        fprintf(stderr, "no %s in %s\n", SNOWFX_PLUGIN_ENTRY_NAME, argv[1]);
        return 1;
    }
    const snowfx_plugin_api *api = NULL;
    const char *error = NULL;
    if (entry(SNOWFX_ABI_VERSION_MAJOR, SNOWFX_ABI_VERSION_MINOR, &api, &error) != SNOWFX_OK) {
        fprintf(stderr, "entry refused: %s\n", error ? error : "(no message)");
        return 1;
    }
    printf("plugin %s %s, ABI %u.%u, %u generators\n", api->plugin_name, api->plugin_version, api->abi_major,
           api->abi_minor, api->generator_count);
    for (uint32_t g = 0; g < api->generator_count; ++g) {
        const snowfx_generator_desc *d = api->generator(g);
        printf("generator %s (flags %u, %u parameters)\n", d->id, d->flags, d->param_count);
        for (uint32_t p = 0; p < d->param_count; ++p) {
            const snowfx_param_desc *q = &d->params[p];
            printf("  %-16s %-6s default ", q->name, type_name(q->type));
            if (q->type == SNOWFX_PARAM_ENUM || q->type == SNOWFX_PARAM_STRING)
                printf("'%s'", q->default_string);
            else if (q->type == SNOWFX_PARAM_VEC3)
                printf("(%g, %g, %g)", q->default_number[0], q->default_number[1], q->default_number[2]);
            else
                printf("%g", q->default_number[0]);
            printf(" [%g, %g] %s\n", q->min_value, q->max_value, q->unit);
        }
    }

    /* A 4 x 4 m plane at y = 0, facing up. */
    static const float positions[] = {-2, 0, -2, 2, 0, -2, 2, 0, 2, -2, 0, 2};
    static const uint32_t indices[] = {0, 2, 1, 0, 3, 2};
    snowfx_mesh_in plane;
    memset(&plane, 0, sizeof plane);
    plane.struct_size = sizeof plane;
    plane.name = "plane";
    plane.object_id = 7;
    plane.flags = SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER;
    plane.transform[0] = plane.transform[4] = plane.transform[8] = 1.0f;
    plane.vertex_count = 4;
    plane.positions = positions;
    plane.triangle_count = 2;
    plane.indices = indices;

    snowfx_param_value params[2];
    memset(params, 0, sizeof params);
    params[0].struct_size = params[1].struct_size = sizeof params[0];
    params[0].name = "depth";
    params[0].type = SNOWFX_PARAM_FLOAT;
    params[0].number[0] = 0.2;
    params[1].name = "sample_spacing";
    params[1].type = SNOWFX_PARAM_FLOAT;
    params[1].number[0] = 0.1;

    snowfx_host host;
    memset(&host, 0, sizeof host);
    host.struct_size = sizeof host;
    host.log = host_log;

    snowfx_generate_input in;
    memset(&in, 0, sizeof in);
    in.struct_size = sizeof in;
    in.mesh_count = 1;
    in.meshes = &plane;
    in.param_count = 2;
    in.params = params;
    in.seed = 1;
    in.host = &host;

    snowfx_result *result = NULL;
    if (api->generate("cover", &in, &result) != SNOWFX_OK) {
        fprintf(stderr, "generate failed: %s\n", api->last_error());
        return 1;
    }
    const snowfx_output *out = api->result_output(result);
    printf("cover: %u meshes, %u point sets, %u stats\n", out->mesh_count, out->points_count, out->stat_count);
    int ok = out->mesh_count == 1;
    for (uint32_t m = 0; m < out->mesh_count; ++m) {
        const snowfx_mesh_out *mesh = &out->meshes[m];
        float ymax = -1e30f;
        for (uint32_t v = 0; v < mesh->vertex_count; ++v)
            if (mesh->positions[3 * v + 1] > ymax) ymax = mesh->positions[3 * v + 1];
        printf("  mesh %s material %s source %d: %u vertices, %u triangles, top at y = %g\n", mesh->name,
               mesh->material, mesh->source_object, mesh->vertex_count, mesh->triangle_count, ymax);
        for (uint32_t a = 0; a < mesh->attribute_count; ++a)
            printf("    attribute %s (%u components)\n", mesh->attributes[a].name, mesh->attributes[a].components);
        ok = ok && mesh->source_object == 7 && ymax > 0.199f && ymax < 0.201f;
    }
    for (uint32_t s = 0; s < out->stat_count; ++s)
        printf("  stat %s = %g %s\n", out->stats[s].name, out->stats[s].value, out->stats[s].unit);
    api->release(result);

    uint64_t hash = 0;
    if (api->output_hash("cover", &in, &hash) != SNOWFX_OK) {
        fprintf(stderr, "output_hash failed: %s\n", api->last_error());
        return 1;
    }
    printf("output hash %016llx\n", (unsigned long long)hash);
    dlclose(lib);
    if (!ok) {
        fprintf(stderr, "unexpected cover output\n");
        return 1;
    }
    printf("C host OK\n");
    return 0;
}
