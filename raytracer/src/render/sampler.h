// Per-pixel low-discrepancy sampler: Owen-scrambled Sobol (0,2) pairs with
// per-dimension index shuffling (Burley 2020, "Practical Hash-based Owen
// Scrambling"). Every value depends only on (pixel, sample index, dimension,
// seed), never on the thread or the order of tiles: images are bit-identical
// for any thread count. Dimensions are consumed in order by get1d/get2d; any
// number of dimensions is available (long random walks included).
#pragma once

#include <glm/glm.hpp>
#include <cstdint>

namespace snowfx::render {

class Sampler {
public:
    Sampler(uint32_t px, uint32_t py, uint32_t sample_index, uint64_t seed);
    // Restart at dimension 0 for another sample of the same pixel.
    void start_sample(uint32_t sample_index);
    float get1d();
    glm::vec2 get2d();
    uint32_t dimension() const { return dimension_; }

private:
    uint64_t pixel_seed_;
    uint32_t index_ = 0;
    uint32_t dimension_ = 0;
};

// 64-bit mixing hash (splitmix64 finaliser), for seeds.
uint64_t mix64(uint64_t x);

}  // namespace snowfx::render
