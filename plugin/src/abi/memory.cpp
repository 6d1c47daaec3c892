// The memory limit generators check their estimates against (generator.h);
// the limit itself and format_gb are snowfx/common/memory_limit.h.
#include "abi/generator.h"

namespace snowfx::plugin {

void require_memory(const Context* ctx, const std::string& param, double bytes, const std::string& what) {
    const uint64_t limit = ctx ? ctx->memory_limit() : default_memory_limit();
    if (!(bytes <= double(limit)))  // NaN and infinity refused too
        throw InvalidArgument(param + ": " + what + " would need an estimated " + format_gb(bytes) +
                              ", above the memory limit of " + format_gb(double(limit)) +
                              " (snowfx --memory-limit GB, or the scene's render/memory_limit_gb)");
}

}  // namespace snowfx::plugin
