// Perlin's improved gradient noise and its fractal sum (fBm), seeded.
//
// Shared by the plugin (mold and cover detail, accumulation terrain and wind)
// and the renderer (scene terrain, noise textures): one noise, written once,
// so a seed means the same field everywhere. Header-only, no state beyond the
// permutation, no dependency on either side; read-only after construction,
// so safe from any thread.
//
// K. Perlin, "Improving Noise", SIGGRAPH 2002: quintic fade 6t^5 - 15t^4 +
// 10t^3 (C2 across cell faces) and the 12 cube-edge gradients picked by the
// low four bits of a permutation hash (16 entries, 4 repeated). The
// permutation is shuffled from the seed (Fisher-Yates driven by SplitMix64),
// so it is the same on every compiler and standard library. The lattice repeats
// every 256 cells.
#pragma once

#include "snowfx/common/rng.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

namespace snowfx::common {

template <class T>  // float or double
class Perlin {
public:
    explicit Perlin(uint64_t seed) {
        std::array<uint8_t, 256> p;
        std::iota(p.begin(), p.end(), 0);
        SplitMix64 rng(seed);
        for (int i = 255; i > 0; --i) std::swap(p[size_t(i)], p[size_t(rng.next_u64() % uint64_t(i + 1))]);
        for (size_t i = 0; i < 512; ++i) perm_[i] = p[i & 255];
    }

    // Noise in about [-1, 1]; 0 at integer
    // lattice points, where its gradient is that point's lattice gradient.
    T noise(T x, T y, T z) const {
        const T fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
        const int X = int(int64_t(fx) & 255), Y = int(int64_t(fy) & 255), Z = int(int64_t(fz) & 255);
        x -= fx, y -= fy, z -= fz;
        const T u = fade(x), v = fade(y), w = fade(z);
        const auto& P = perm_;
        const int A = P[X] + Y, AA = P[A] + Z, AB = P[A + 1] + Z;
        const int B = P[X + 1] + Y, BA = P[B] + Z, BB = P[B + 1] + Z;
        return lerp(w,
                    lerp(v, lerp(u, grad(P[AA], x, y, z), grad(P[BA], x - 1, y, z)),
                         lerp(u, grad(P[AB], x, y - 1, z), grad(P[BB], x - 1, y - 1, z))),
                    lerp(v, lerp(u, grad(P[AA + 1], x, y, z - 1), grad(P[BA + 1], x - 1, y, z - 1)),
                         lerp(u, grad(P[AB + 1], x, y - 1, z - 1), grad(P[BB + 1], x - 1, y - 1, z - 1))));
    }

    // Fractional Brownian motion: `octaves` layers, each at `lacunarity` times
    // the frequency and `gain` times the amplitude of the one before, divided
    // by the total amplitude (so still about [-1, 1]). Each octave is shifted
    // so the layers' lattice zeros do not line up.
    T fbm(T x, T y, T z, int octaves, T lacunarity = T(2), T gain = T(0.5)) const {
        T sum = 0, amp = 1, norm = 0, f = 1;
        for (int o = 0; o < octaves; ++o) {
            sum += amp * noise(x * f + T(17.3) * o, y * f + T(5.1) * o, z * f + T(31.7) * o);
            norm += amp;
            amp *= gain;
            f *= lacunarity;
        }
        return norm > 0 ? sum / norm : T(0);
    }

private:
    static T fade(T t) { return t * t * t * (t * (t * 6 - 15) + 10); }
    static T lerp(T t, T a, T b) { return a + t * (b - a); }
    // Dot product of (x, y, z) with gradient `hash & 15` of Perlin's table.
    static T grad(int hash, T x, T y, T z) {
        const int h = hash & 15;
        const T u = h < 8 ? x : y;
        const T v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
        return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
    }

    std::array<uint8_t, 512> perm_;
};

}  // namespace snowfx::common
