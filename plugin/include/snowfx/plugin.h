/*
 * snowfx plugin C ABI — the only public header of the snow plugin.
 *
 * C99, no C++ types, no exceptions across the boundary. One exported symbol:
 * snowfx_plugin_entry(). The host passes the ABI version it was built
 * against; the plugin refuses a different major version and returns a table
 * of functions otherwise. Every struct starts with `struct_size` so either
 * side can detect an older or newer layout: structs are only ever extended by
 * appending fields (minor version bump); incompatible changes bump the major.
 *
 * Ownership: all input memory belongs to the host and is only read during the
 * call. All output memory belongs to the plugin until the host calls
 * release() on the result.
 *
 * Determinism: the same generator, parameters, inputs and seed give
 * bit-identical outputs, whatever the thread count.
 *
 * Conventions: metres, kilograms, Y up, angles in degrees in parameters,
 * 3x4 transforms column-major (Embree's RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR:
 * m[0..2] = first column (x axis), m[9..11] = translation).
 */
#ifndef SNOWFX_PLUGIN_H
#define SNOWFX_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SNOWFX_ABI_VERSION_MAJOR 1u
#define SNOWFX_ABI_VERSION_MINOR 1u

#if defined(_WIN32)
#define SNOWFX_EXPORT __declspec(dllexport)
#else
#define SNOWFX_EXPORT __attribute__((visibility("default")))
#endif

/* ---- status codes ------------------------------------------------------ */
typedef enum snowfx_status {
    SNOWFX_OK = 0,
    SNOWFX_ERROR_INVALID_ARGUMENT = 1, /* a parameter or input is wrong */
    SNOWFX_ERROR_VERSION = 2,          /* ABI major version mismatch */
    SNOWFX_ERROR_NOT_FOUND = 3,        /* unknown generator id */
    SNOWFX_ERROR_CANCELLED = 4,        /* host asked to cancel */
    SNOWFX_ERROR_OUT_OF_MEMORY = 5,
    SNOWFX_ERROR_INTERNAL = 6,
    SNOWFX_ERROR_OUTPUT = 7            /* a file the generator writes could not be written (1.1) */
} snowfx_status;

/* ---- parameter schema --------------------------------------------------- */
typedef enum snowfx_param_type {
    SNOWFX_PARAM_BOOL = 0,  /* number[0] is 0 or 1 */
    SNOWFX_PARAM_INT = 1,   /* number[0], integral */
    SNOWFX_PARAM_FLOAT = 2, /* number[0] */
    SNOWFX_PARAM_VEC3 = 3,  /* number[0..2] */
    SNOWFX_PARAM_ENUM = 4,  /* string, one of enum_values */
    SNOWFX_PARAM_STRING = 5 /* string */
} snowfx_param_type;

typedef struct snowfx_param_desc {
    uint32_t struct_size;
    const char *name;           /* snake_case, unique within a generator */
    snowfx_param_type type;
    double default_number[3];   /* for BOOL/INT/FLOAT/VEC3 */
    const char *default_string; /* for ENUM/STRING; NULL otherwise */
    double min_value;           /* inclusive range for numbers (each component) */
    double max_value;
    const char *enum_values;    /* ENUM: '|'-separated choices; NULL otherwise */
    const char *unit;           /* "m", "deg", "kg/m^3", "" ... */
    const char *doc;            /* one or two sentences */
} snowfx_param_desc;

/* Generator flags. */
#define SNOWFX_GENERATOR_ANIMATED 1u /* output depends on time/frame: do not cache across frames */

typedef struct snowfx_generator_desc {
    uint32_t struct_size;
    const char *id;  /* "cover", "flakes", "snowfall", ... */
    const char *doc;
    uint32_t flags;
    uint32_t param_count;
    const snowfx_param_desc *params;
} snowfx_generator_desc;

/* ---- host services ------------------------------------------------------ */
typedef enum snowfx_log_level {
    SNOWFX_LOG_DEBUG = 0,
    SNOWFX_LOG_INFO = 1,
    SNOWFX_LOG_WARNING = 2,
    SNOWFX_LOG_ERROR = 3
} snowfx_log_level;

typedef struct snowfx_host {
    uint32_t struct_size;
    void *user;
    /* Any of these may be NULL. They may be called from several threads. */
    void (*log)(void *user, snowfx_log_level level, const char *message);
    void (*progress)(void *user, const char *stage, double fraction /* 0..1 */);
    int (*cancelled)(void *user); /* non-zero: stop and return SNOWFX_ERROR_CANCELLED */
    /* 1.1: the memory (bytes) the generator may use; it refuses parameters
     * whose estimated peak exceeds it, with SNOWFX_ERROR_INVALID_ARGUMENT
     * naming the parameter, before allocating. 0: the plugin's own default
     * (a share of the machine's memory). Read only when struct_size covers it. */
    uint64_t memory_limit;
} snowfx_host;

/* ---- inputs ------------------------------------------------------------- */
typedef struct snowfx_param_value {
    uint32_t struct_size;
    const char *name;
    snowfx_param_type type;
    double number[3];
    const char *string;
} snowfx_param_value;

/* Per-vertex attribute: vertex_count * components floats. */
typedef struct snowfx_attribute {
    uint32_t struct_size;
    const char *name; /* inputs: "mask" (0 = no snow .. 1); outputs: "snow_depth" (m) ... */
    uint32_t components;
    const float *data;
} snowfx_attribute;

/* Input mesh roles. */
#define SNOWFX_MESH_TARGET 1u   /* the generator acts on it (receives snow) */
#define SNOWFX_MESH_OCCLUDER 2u /* it blocks falling snow / the sky */

typedef struct snowfx_mesh_in {
    uint32_t struct_size;
    const char *name;
    uint32_t object_id;
    uint32_t flags;            /* SNOWFX_MESH_* */
    float transform[12];       /* object to world, 3x4 column-major */
    uint32_t vertex_count;
    const float *positions;    /* vertex_count * 3, object space */
    const float *normals;      /* optional: vertex_count * 3 */
    const float *uvs;          /* optional: vertex_count * 2 */
    uint32_t triangle_count;
    const uint32_t *indices;   /* triangle_count * 3 */
    uint32_t attribute_count;
    const snowfx_attribute *attributes;
} snowfx_mesh_in;

typedef struct snowfx_generate_input {
    uint32_t struct_size;
    uint32_t mesh_count;
    const snowfx_mesh_in *meshes;
    uint32_t param_count; /* parameters not given take the schema default */
    const snowfx_param_value *params;
    uint64_t seed;
    int32_t frame;        /* frame number being rendered */
    double time;          /* seconds since the start of the shot, at shutter open */
    double shutter;       /* shutter length in seconds (for motion samples) */
    double fps;           /* frames per second of the shot */
    const snowfx_host *host; /* may be NULL */
} snowfx_generate_input;

/* ---- outputs ------------------------------------------------------------ */
typedef struct snowfx_mesh_out {
    uint32_t struct_size;
    const char *name;
    const char *material;     /* suggested material: "snow", "ice", "terrain", ... */
    int32_t source_object;    /* object_id of the input it came from, or -1 */
    uint32_t vertex_count;
    const float *positions;   /* world space (prototypes: prototype space), vertex_count * 3 */
    const float *normals;     /* optional */
    const float *uvs;         /* optional */
    uint32_t triangle_count;
    const uint32_t *indices;
    uint32_t attribute_count;
    const snowfx_attribute *attributes;
} snowfx_mesh_out;

/* Spheres, Embree sphere-point layout: x y z radius per point. */
typedef struct snowfx_points_out {
    uint32_t struct_size;
    const char *name;
    const char *material;
    uint32_t count;
    const float *xyzr;
} snowfx_points_out;

/* Instances of prototypes. transforms: count * motion_steps * 12 floats,
 * instance-major; motion_steps >= 1 samples evenly spaced over the shutter. */
typedef struct snowfx_instances_out {
    uint32_t struct_size;
    const char *name;
    uint32_t count;
    uint32_t motion_steps;
    const uint32_t *prototype_ids; /* index into snowfx_output.prototypes */
    const float *transforms;
} snowfx_instances_out;

/* A float image (row-major, top row first, channels interleaved). */
typedef struct snowfx_image_out {
    uint32_t struct_size;
    const char *name;
    uint32_t width, height, channels;
    const float *pixels;
} snowfx_image_out;

/* A named scalar the generator reports (snow mass, SWE, cap losses...). */
typedef struct snowfx_stat {
    uint32_t struct_size;
    const char *name;
    double value;
    const char *unit;
} snowfx_stat;

/* ABI 1.1. Instances that are small particles (falling snow), described as a
 * medium too, so that a host may draw the far ones as cheaper primitives or
 * as a homogeneous participating medium with the same statistics: the same
 * prototypes, sizes and orientations, number_density per m^3, placed
 * independently. The instances fill particle_min..max uniformly; the medium
 * extends over medium_min..max (which contains it), where the host draws no
 * instance itself. */
typedef struct snowfx_particle_medium_out {
    uint32_t struct_size;
    const char *name;
    uint32_t instances;           /* index into snowfx_output.instances */
    float particle_min[3], particle_max[3];  /* m */
    float medium_min[3], medium_max[3];      /* m */
    double number_density;        /* particles per m^3 */
    /* 4 floats per prototype of the output: the area (m^2, at instance scale 1)
     * and unit normal (prototype space) of the flat disc whose cross-section
     * stands for the prototype's: a plate's own face, or twice the mean
     * silhouette of a tumbling clump (its discs tumble with it). */
    const float *prototype_discs;
    /* Level-of-detail hints: draw an instance as its disc once its projected
     * diameter is below disc_pixels, and use the medium beyond the distance at
     * which the mean particle spans medium_pixels; 0 disables either. */
    float disc_pixels;
    float medium_pixels;
} snowfx_particle_medium_out;

typedef struct snowfx_output {
    uint32_t struct_size;
    uint32_t mesh_count;
    const snowfx_mesh_out *meshes;
    uint32_t points_count;
    const snowfx_points_out *points;
    uint32_t prototype_count;
    const snowfx_mesh_out *prototypes;
    uint32_t instances_count;
    const snowfx_instances_out *instances;
    uint32_t image_count;
    const snowfx_image_out *images;
    uint32_t stat_count;
    const snowfx_stat *stats;
    /* ABI 1.1 (present when struct_size covers them) */
    uint32_t medium_count;
    const snowfx_particle_medium_out *media;
} snowfx_output;

typedef struct snowfx_result snowfx_result; /* opaque, plugin-owned */

/* ---- the function table ------------------------------------------------- */
typedef struct snowfx_plugin_api {
    uint32_t struct_size;
    uint32_t abi_major, abi_minor;
    const char *plugin_name;
    const char *plugin_version;

    uint32_t generator_count;
    /* NULL when index >= generator_count. Valid for the plugin's lifetime. */
    const snowfx_generator_desc *(*generator)(uint32_t index);

    /* Validates parameters and inputs, runs the generator. On success *out
     * holds a result the host must release(); on failure *out is NULL and
     * last_error() says why (naming the parameter). */
    snowfx_status (*generate)(const char *generator_id, const snowfx_generate_input *in,
                              snowfx_result **out);
    const snowfx_output *(*result_output)(const snowfx_result *result);
    void (*release)(snowfx_result *result);

    /* Hash of everything that determines the output (generator, parameters
     * with defaults filled in, inputs, seed; time and frame only for animated
     * generators): equal hashes mean equal outputs, for caching. */
    snowfx_status (*output_hash)(const char *generator_id, const snowfx_generate_input *in,
                                 uint64_t *hash);

    /* Last error message of the calling thread; "" when none. */
    const char *(*last_error)(void);
} snowfx_plugin_api;

/* The one exported symbol. On a major version mismatch returns
 * SNOWFX_ERROR_VERSION, sets *api to NULL and *error to a static message;
 * otherwise SNOWFX_OK. `error` may be NULL. */
SNOWFX_EXPORT snowfx_status snowfx_plugin_entry(uint32_t host_abi_major, uint32_t host_abi_minor,
                                                const snowfx_plugin_api **api, const char **error);

typedef snowfx_status (*snowfx_plugin_entry_fn)(uint32_t, uint32_t, const snowfx_plugin_api **,
                                                const char **);
#define SNOWFX_PLUGIN_ENTRY_NAME "snowfx_plugin_entry"

#ifdef __cplusplus
}
#endif
#endif /* SNOWFX_PLUGIN_H */
