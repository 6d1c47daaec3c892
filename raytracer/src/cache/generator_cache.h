// On-disk cache of generator outputs, so a static generator (cover, mold,
// grains) runs once per job rather than once per farm chunk or process.
//
// Key: the plugin's output_hash (everything that determines the output:
// generator, parameters with defaults, inputs, seed) mixed with a salt the
// host chooses (plugin name + version, so a new plugin build never reads an
// old build's snow). One file per key: DIR/<16 hex digits>.sfxgeo, written to
// a temporary file and renamed, so readers never see half a file.
//
// File: header { magic "SNOWFXGC", format version, byte-order mark, key,
// payload size, payload FNV-1a checksum } then the payload (geometry, mesh
// sources, stats). Anything unexpected (wrong magic/version, short file, bad
// checksum, out-of-range counts) is a miss with a one-line warning: the
// generator simply runs again and the entry is rewritten.
#pragma once

#include "scene/geometry.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace snowfx::cache {

// What one generator run produced (host::GeneratorRun without the host types).
struct CachedOutput {
    FrameGeometry geometry;
    std::vector<int32_t> mesh_sources;                    // per geometry.meshes
    std::vector<std::pair<std::string, double>> stats;    // the plugin's reported figures
};

constexpr uint32_t kCacheFormatVersion = 1;

class GeneratorCache {
public:
    // `dir` empty: a disabled cache (every load misses, store does nothing).
    explicit GeneratorCache(std::string dir, std::function<void(const std::string&)> warn = {});

    // $SNOWFX_CACHE if set (empty or "off" disables), else ".snowfx-cache"
    // in the folder of `output_path` (the render's output pattern).
    static std::string default_dir(const std::string& output_path);

    bool enabled() const { return !dir_.empty(); }
    const std::string& dir() const { return dir_; }
    uint64_t key(uint64_t output_hash, const std::string& salt) const;
    std::string path_of(uint64_t key) const;

    // nullopt on a miss; a damaged entry warns (naming the file) and misses.
    std::optional<CachedOutput> load(uint64_t output_hash, const std::string& salt) const;
    // Creates the folder if needed. Returns false (after a warning) when it
    // cannot write: a cache failure never fails a render.
    bool store(uint64_t output_hash, const std::string& salt, const CachedOutput& out) const;

private:
    std::string dir_;
    std::function<void(const std::string&)> warn_;
};

// The payload alone (used by load/store; exposed for tests).
std::string serialize(const CachedOutput& out);
// Throws std::runtime_error with the reason on malformed data.
CachedOutput deserialize(const std::string& payload);

}  // namespace snowfx::cache
