#include "scene/memory_limit.h"

#include "scene/errors.h"

#include <cstdio>
#include <fstream>
#include <unistd.h>

namespace snowfx {

namespace {

uint64_t cgroup_limit() {
    for (const char* f : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
        std::ifstream in(f);
        unsigned long long v = 0;
        if (in >> v && v > 0) return v;  // "max" does not parse: no limit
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

uint64_t memory_limit_bytes(double gb) { return gb > 0 ? uint64_t(gb * 1e9) : default_memory_limit(); }

std::string format_gb(double bytes) {
    char b[32];
    std::snprintf(b, sizeof b, bytes < 1e8 ? "%.3f GB" : "%.1f GB", bytes / 1e9);
    return b;
}

void check_memory(const std::string& file, const std::string& json_path, const std::string& what, double bytes,
                  uint64_t limit) {
    if (bytes <= double(limit)) return;
    throw InputError(file + ": " + (json_path.empty() ? "" : json_path + ": ") + what + " would need an estimated " +
                     format_gb(bytes) + ", above the memory limit of " + format_gb(double(limit)) +
                     " (--memory-limit GB or /render/memory_limit_gb)");
}

}  // namespace snowfx
