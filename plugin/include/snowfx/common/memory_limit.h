// The default memory limit and how a size is printed, shared by the plugin
// (abi/memory.cpp: require_memory) and the renderer (scene/memory_limit.cpp:
// check_memory), so both refuse work at the same limit and word it alike.
// Header-only; POSIX only (sysconf and the cgroup files under /sys).
#pragma once

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

namespace snowfx::common {

// The limit a cgroup file holds, in bytes; 0 when the file is missing, holds
// "max" (no limit) or anything else that is not a positive integer.
inline uint64_t read_cgroup_limit(const char* path) {
    std::ifstream in(path);
    unsigned long long v = 0;
    return in >> v && v > 0 ? uint64_t(v) : 0;
}

// The cgroup's memory limit (v2 memory.max, then v1), 0 when there is none.
inline uint64_t cgroup_memory_limit() {
    for (const char* f : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"})
        if (const uint64_t v = read_cgroup_limit(f)) return v;
    return 0;
}

// 80 % of the machine's physical memory, or of the cgroup's limit when lower
// (a container's processes are killed at the cgroup's limit, not the machine's);
// the 20 % left is for the OS, the host and estimates that fall short.
inline uint64_t default_memory_limit() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
    uint64_t machine = pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) : (uint64_t(8) << 30);
    const uint64_t cg = cgroup_memory_limit();
    if (cg > 0 && cg < machine) machine = cg;
    return machine / 5 * 4;
}

// "19.9 GB" (1 GB = 1e9 bytes); three decimals below 0.1 GB ("0.050 GB").
inline std::string format_gb(double bytes) {
    char b[32];
    std::snprintf(b, sizeof b, bytes < 1e8 ? "%.3f GB" : "%.1f GB", bytes / 1e9);
    return b;
}

}  // namespace snowfx::common
