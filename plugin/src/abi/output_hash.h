// 64-bit FNV-1a hash of everything that determines a generator's output.
#pragma once

#include "abi/generator.h"

namespace snowfx::plugin {

class Fnv1a {
public:
    void bytes(const void* data, size_t n) {
        auto p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ull;
    }
    template <class T> void pod(const T& v) { bytes(&v, sizeof(T)); }
    void str(const char* s) {
        std::string t = s ? s : "";
        uint64_t n = t.size();
        pod(n);
        bytes(t.data(), t.size());
    }
    uint64_t value() const { return h_; }
private:
    uint64_t h_ = 0xcbf29ce484222325ull;
};

// Generator id, parameters (validated, defaults filled, table order), input
// meshes, seed, and time/frame/shutter/fps only for animated generators.
// Throws InvalidArgument on bad parameters, like generate().
uint64_t output_hash(const Generator& g, const snowfx_generate_input& in);

}  // namespace snowfx::plugin
