#include "render/sampling/sampler.h"

#include <array>

namespace snowfx::render::sobol {
namespace {

// Direction vectors of the second Sobol dimension.
constexpr uint32_t direction(int k) {
    uint32_t v = 1u << 31;
    for (int j = 1; j <= k; ++j) v ^= v >> 1;
    return v;
}

constexpr Sobol1ReversedTables make_tables() {
    Sobol1ReversedTables tables{};
    for (int b = 0; b < 4; ++b)
        for (int x = 0; x < 256; ++x) {
            uint32_t r = 0;
            for (int k = 0; k < 8; ++k)
                if (x & (1 << k)) r ^= direction(8 * b + k);
            tables.t[b][x] = reverse_bits(r);
        }
    return tables;
}

}  // namespace

constexpr Sobol1ReversedTables kSobol1Reversed = make_tables();

uint32_t sobol2(uint32_t i) {
    // Direction vectors V_k = V_{k-1} ^ V_{k-2} ^ (V_{k-2} >> 2), V_1 = 1/2, V_2 = 3/4.
    static const auto table = [] {
        std::array<uint32_t, 32> v{};
        v[0] = 1u << 31;
        v[1] = 3u << 30;
        for (int k = 2; k < 32; ++k) v[k] = v[k - 1] ^ v[k - 2] ^ (v[k - 2] >> 2);
        return v;
    }();
    uint32_t r = 0;
    for (int k = 0; i; ++k, i >>= 1)
        if (i & 1) r ^= table[size_t(k)];
    return r;
}

uint32_t sobol1(uint32_t i) {
    uint32_t r = 0;
    for (int k = 0; i; ++k, i >>= 1)
        if (i & 1) r ^= direction(k);
    return r;
}

}  // namespace snowfx::render::sobol
