/* A hostile or broken plugin for the reliability tests (built twice):
 *  - its constructor writes $SNOWFX_TEST_MARKER, so a test sees whether the
 *    host ever mapped it (a scene must not be able to make it do so);
 *  - it publishes one generator "dummy" whose table entries are NULL
 *    (generate, result_output, release, output_hash), as a careless plugin
 *    would: the host must refuse it at load, not crash calling it. */
#include "snowfx/plugin.h"

#include <stdio.h>
#include <stdlib.h>

__attribute__((constructor)) static void mark(void) {
    const char *m = getenv("SNOWFX_TEST_MARKER");
    if (!m) return;
    FILE *f = fopen(m, "w");
    if (f) {
        fputs("the plugin's constructor ran\n", f);
        fclose(f);
    }
}

static const snowfx_generator_desc dummy = {sizeof(snowfx_generator_desc), "dummy", "does nothing", 0, 0, NULL};

static const snowfx_generator_desc *generator(uint32_t i) { return i == 0 ? &dummy : NULL; }
static const char *last_error(void) { return ""; }

static const snowfx_plugin_api api = {
    sizeof(snowfx_plugin_api), SNOWFX_ABI_VERSION_MAJOR, SNOWFX_ABI_VERSION_MINOR, "nullfn", "0",
    1, generator, NULL /* generate */, NULL, NULL, NULL, last_error};

SNOWFX_EXPORT snowfx_status snowfx_plugin_entry(uint32_t major, uint32_t minor, const snowfx_plugin_api **out,
                                                const char **error) {
    (void)major, (void)minor;
    if (error) *error = "";
    *out = &api;
    return SNOWFX_OK;
}
