#include "scene/memory_limit.h"

#include "scene/errors.h"

namespace snowfx {

uint64_t memory_limit_bytes(double gb) { return gb > 0 ? uint64_t(gb * 1e9) : default_memory_limit(); }

void check_memory(const std::string& file, const std::string& json_path, const std::string& what, double bytes,
                  uint64_t limit) {
    if (bytes <= double(limit)) return;
    throw InputError(file + ": " + (json_path.empty() ? "" : json_path + ": ") + what + " would need an estimated " +
                     format_gb(bytes) + ", above the memory limit of " + format_gb(double(limit)) +
                     " (--memory-limit GB or /render/memory_limit_gb)");
}

}  // namespace snowfx
