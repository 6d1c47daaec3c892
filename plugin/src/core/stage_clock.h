// Wall time per stage of a generator (cover, mold), for their stage timers.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace snowfx::plugin::core {

// Appends the wall time since the last call (or construction) to `out`.
struct StageClock {
    std::vector<std::pair<std::string, double>>& out;
    std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
    void operator()(const char* stage) {
        const auto now = std::chrono::steady_clock::now();
        out.emplace_back(stage, std::chrono::duration<double>(now - last).count());
        last = now;
    }
};

}  // namespace snowfx::plugin::core
