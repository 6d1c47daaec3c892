#include "cache/generator_cache.h"

#include "io/input_file.h"
#include "io/output_file.h"

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace snowfx::cache {
namespace fs = std::filesystem;
namespace {

constexpr char kMagic[8] = {'S', 'N', 'O', 'W', 'F', 'X', 'G', 'C'};
constexpr uint32_t kByteOrder = 0x01020304;

struct Header {
    char magic[8];
    uint32_t version;
    uint32_t byte_order;
    uint64_t key;
    uint64_t payload_size;
    uint64_t checksum;
};
static_assert(sizeof(Header) == 40);

uint64_t fnv1a(const void* data, size_t n, uint64_t h = 0xcbf29ce484222325ull) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

}  // namespace

GeneratorCache::GeneratorCache(std::string dir, std::function<void(const std::string&)> warn)
    : dir_(std::move(dir)), warn_(std::move(warn)) {
    if (!warn_) warn_ = [](const std::string& m) { std::fprintf(stderr, "snowfx: warning: %s\n", m.c_str()); };
}

std::string GeneratorCache::default_dir(const std::string& output_path) {
    if (const char* env = std::getenv("SNOWFX_CACHE")) {
        const std::string v = env;
        return (v.empty() || v == "off" || v == "0") ? std::string() : v;
    }
    const fs::path parent = fs::path(output_path).parent_path();
    return (parent.empty() ? fs::path(".snowfx-cache") : parent / ".snowfx-cache").string();
}

uint64_t GeneratorCache::key(uint64_t output_hash, const std::string& salt) const {
    uint64_t h = fnv1a(&output_hash, sizeof output_hash);
    return fnv1a(salt.data(), salt.size(), h);
}

std::string GeneratorCache::path_of(uint64_t key) const {
    char name[32];
    std::snprintf(name, sizeof name, "%016" PRIx64 ".sfxgeo", key);
    return (fs::path(dir_) / name).string();
}

std::optional<CachedOutput> GeneratorCache::load(uint64_t output_hash, const std::string& salt) const {
    if (!enabled()) return std::nullopt;
    const uint64_t k = key(output_hash, salt);
    const std::string path = path_of(k);
    auto damaged = [&](const std::string& why) -> std::optional<CachedOutput> {
        warn_("cache entry " + path + " ignored (" + why + "); the generator runs again");
        return std::nullopt;
    };
    const std::string kind = io::file_kind(path);
    if (kind == "missing") return std::nullopt;  // plain miss
    if (!kind.empty()) return damaged(kind + ", not a regular file");  // a FIFO would block the open
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    Header h{};
    if (!in.read(reinterpret_cast<char*>(&h), sizeof h)) return damaged("shorter than its header");
    if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0) return damaged("not a snowfx cache file");
    if (h.byte_order != kByteOrder) return damaged("written on a machine of another byte order");
    if (h.version != kCacheFormatVersion)
        return damaged("format version " + std::to_string(h.version) + ", expected " +
                       std::to_string(kCacheFormatVersion));
    if (h.key != k) return damaged("its key does not match its name");
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (ec || size != sizeof h + h.payload_size) return damaged("size does not match its header (truncated?)");
    std::string payload(h.payload_size, '\0');
    if (!in.read(payload.data(), std::streamsize(payload.size()))) return damaged("truncated");
    if (fnv1a(payload.data(), payload.size()) != h.checksum) return damaged("checksum mismatch");
    try {
        return deserialize(payload);
    } catch (const std::exception& e) {
        return damaged(e.what());
    }
}

bool GeneratorCache::store(uint64_t output_hash, const std::string& salt, const CachedOutput& out) const {
    if (!enabled()) return false;
    const uint64_t k = key(output_hash, salt);
    const std::string path = path_of(k);
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) {
        warn_("cannot create the cache folder " + dir_ + ": " + ec.message());
        return false;
    }
    const std::string payload = serialize(out);
    Header h{};
    std::memcpy(h.magic, kMagic, sizeof kMagic);
    h.version = kCacheFormatVersion;
    h.byte_order = kByteOrder;
    h.key = k;
    h.payload_size = payload.size();
    h.checksum = fnv1a(payload.data(), payload.size());
    // A unique temporary name per process and write (farm tasks may write the same entry at once).
    try {
        io::AtomicFile f(path);
        f.write(&h, sizeof h);
        f.write(payload.data(), payload.size());
        f.commit();
    } catch (const std::exception& e) {
        warn_(std::string("cannot write the cache entry: ") + e.what());
        return false;
    }
    return true;
}

}  // namespace snowfx::cache
