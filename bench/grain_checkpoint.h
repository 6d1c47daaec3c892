// A settle's checkpoint file for bench_plugin_grains (its option checkpoint):
// the solver's GrainState (pbd_solver.h) and the run's counters, so a settle
// longer than one sitting is stopped and resumed bit-identically, its wall and
// CPU seconds summed over the segments. Written to FILE.tmp, then renamed.
#pragma once

#include "grains/pbd_solver.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace snowfx::bench {

struct SettleCounters {
    uint64_t grains = 0, lost = 0, substeps = 0, segments = 0;
    double simulated = 0, wall = 0, cpu = 0, relax_wall = 0;
    float radius = 0;  // the run's grain radius: a resume must match it
};

namespace detail {
constexpr char kCheckpointMagic[8] = {'S', 'N', 'O', 'W', 'G', 'R', 'N', '2'};
template <class T>
void put(std::ofstream& f, const std::vector<T>& v) {
    const uint64_t n = v.size();
    f.write(reinterpret_cast<const char*>(&n), sizeof n);
    f.write(reinterpret_cast<const char*>(v.data()), std::streamsize(n * sizeof(T)));
}
template <class T>
bool get(std::ifstream& f, std::vector<T>& v) {
    uint64_t n = 0;
    if (!f.read(reinterpret_cast<char*>(&n), sizeof n) || n > (uint64_t(1) << 32)) return false;
    v.resize(n);
    return bool(f.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T))));
}
}  // namespace detail

// Returns "" on success, else what went wrong.
inline std::string write_checkpoint(const std::string& path, const plugin::grains::GrainState& s, const SettleCounters& c) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) return "cannot open " + tmp + " for writing";
        f.write(detail::kCheckpointMagic, sizeof detail::kCheckpointMagic);
        f.write(reinterpret_cast<const char*>(&c), sizeof c);
        f.write(reinterpret_cast<const char*>(&s.r_max), sizeof s.r_max);
        detail::put(f, s.x), detail::put(f, s.v), detail::put(f, s.omega), detail::put(f, s.r),
            detail::put(f, s.asleep), detail::put(f, s.slow), detail::put(f, s.anchor);
        if (!f.flush()) return "cannot write " + tmp;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) return "cannot rename " + tmp + " to " + path;
    return "";
}

// Returns "" on success, else what went wrong (a missing file included).
inline std::string read_checkpoint(const std::string& path, plugin::grains::GrainState& s, SettleCounters& c) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return "cannot open " + path;
    char magic[sizeof detail::kCheckpointMagic];
    if (!f.read(magic, sizeof magic) || std::memcmp(magic, detail::kCheckpointMagic, sizeof magic) != 0)
        return path + ": not a grain settle checkpoint (expected SNOWGRN2)";
    if (!f.read(reinterpret_cast<char*>(&c), sizeof c) || !f.read(reinterpret_cast<char*>(&s.r_max), sizeof s.r_max) ||
        !detail::get(f, s.x) || !detail::get(f, s.v) || !detail::get(f, s.omega) || !detail::get(f, s.r) ||
        !detail::get(f, s.asleep) || !detail::get(f, s.slow) || !detail::get(f, s.anchor))
        return path + ": truncated checkpoint";
    return "";
}

}  // namespace snowfx::bench
