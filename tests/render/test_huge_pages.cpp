// HugePageAllocator (huge_pages.h), the allocator of a static mesh's hit
// records: arrays of 2 MB or more start on a 2 MB boundary (so the kernel
// can back them with huge pages), smaller ones keep their type's alignment,
// and either kind holds and copies its elements like std::vector's default.
#include "render/embree_scene.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

using namespace snowfx::render;

namespace {

using Records = std::vector<HitTriangle, HugePageAllocator<HitTriangle>>;

HitTriangle record(uint32_t i) {
    const float f = float(i);
    return {{f, 0, 0}, i, {0, f, 0}, i + 1, {0, 0, f}, i + 2, {f, f, f}};
}

bool same(const HitTriangle& a, const HitTriangle& b) {
    return a.p0 == b.p0 && a.p1 == b.p1 && a.p2 == b.p2 && a.ng == b.ng && a.i0 == b.i0 && a.i1 == b.i1 &&
           a.i2 == b.i2;
}

}  // namespace

TEST(HugePages, LargeArraysStartOnA2MBBoundary) {
    constexpr size_t kHuge = HugePageAllocator<HitTriangle>::kHugePage;
    Records big(kHuge / sizeof(HitTriangle) * 3 + 5);  // 3 huge pages and a bit
    EXPECT_EQ(reinterpret_cast<uintptr_t>(big.data()) % kHuge, 0u);
    Records small(100);  // 6.4 KB: ordinary pages, the type's own alignment
    EXPECT_EQ(reinterpret_cast<uintptr_t>(small.data()) % alignof(HitTriangle), 0u);
}

TEST(HugePages, HoldsGrowsAndCopiesItsElements) {
    constexpr size_t kHuge = HugePageAllocator<HitTriangle>::kHugePage;
    Records r;
    const uint32_t n = uint32_t(kHuge / sizeof(HitTriangle)) + 1000;  // crosses from small to large blocks
    for (uint32_t i = 0; i < n; ++i) r.push_back(record(i));
    const Records copy = r;
    ASSERT_EQ(copy.size(), size_t(n));
    for (uint32_t i = 0; i < n; i += 997) EXPECT_TRUE(same(copy[i], record(i))) << i;
    EXPECT_TRUE(same(copy.back(), record(n - 1)));
    r.clear();
    r.shrink_to_fit();
    EXPECT_TRUE(same(copy[n / 2], record(n / 2)));
}
