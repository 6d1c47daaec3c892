// The memory limit generators check their estimates against (generator.h).
#include "abi/generator.h"

#include <cstdio>
#include <fstream>
#include <unistd.h>

namespace snowfx::plugin {

namespace {

// The cgroup's memory limit (v2, then v1), 0 when there is none.
uint64_t cgroup_limit() {
    for (const char* f : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
        std::ifstream in(f);
        unsigned long long v = 0;
        if (in >> v && v > 0) return v;  // "max" fails to parse: no limit
    }
    return 0;
}

}  // namespace

uint64_t default_memory_limit() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
    uint64_t machine = pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) : (uint64_t(8) << 30);
    const uint64_t cg = cgroup_limit();
    if (cg > 0 && cg < machine) machine = cg;
    return machine / 5 * 4;
}

std::string format_gb(double bytes) {
    char b[32];
    std::snprintf(b, sizeof b, bytes < 1e8 ? "%.3f GB" : "%.1f GB", bytes / 1e9);
    return b;
}

void require_memory(const Context* ctx, const std::string& param, double bytes, const std::string& what) {
    const uint64_t limit = ctx ? ctx->memory_limit() : default_memory_limit();
    if (!(bytes <= double(limit)))  // NaN and infinity refused too
        throw InvalidArgument(param + ": " + what + " would need an estimated " + format_gb(bytes) +
                              ", above the memory limit of " + format_gb(double(limit)) +
                              " (snowfx --memory-limit GB, or the scene's render/memory_limit_gb)");
}

}  // namespace snowfx::plugin
