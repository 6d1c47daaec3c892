// Allocator for large arrays read at random during the render (a static
// mesh's hit records: 64 bytes per triangle, 56 MB for the dragon): arrays
// of 2 MB or more are 2 MB aligned and advised onto transparent huge pages
// (MADV_HUGEPAGE; the system default here is "madvise"), so a random read
// costs a cache miss but rarely a TLB miss and page walk as well, and the
// array is faulted in 2 MB at a time when it is built. Smaller arrays, or a
// system without THP, get ordinary pages: the advice is only a hint.
// advise_huge_pages gives the same advice for a buffer another allocator
// made (the film's layers, std::vector<float>), whose zero fill otherwise
// faults page by page (measured: docs/renderer.md, "Measured choices").
#pragma once

#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

namespace snowfx::render {

constexpr size_t kHugePageBytes = size_t(2) << 20;

// The whole 2 MB pages inside [p, p + bytes), as addresses [begin, end)
// (begin == end: none).
struct PageSpan { uintptr_t begin, end; };
inline PageSpan huge_page_interior(const void* p, size_t bytes) {
    const uintptr_t a = reinterpret_cast<uintptr_t>(p);
    const uintptr_t begin = (a + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
    const uintptr_t end = (a + bytes) / kHugePageBytes * kHugePageBytes;
    return {begin, std::max(begin, end)};
}

// Advises the whole 2 MB pages of [p, p + bytes) onto transparent huge pages.
// Called before the buffer is first written, they are faulted in 2 MB at a
// time. False when there is no whole huge page or the system refuses (a hint only).
inline bool advise_huge_pages(void* p, size_t bytes) {
    const PageSpan s = huge_page_interior(p, bytes);
    if (s.end == s.begin) return false;
    return madvise(reinterpret_cast<void*>(s.begin), s.end - s.begin, MADV_HUGEPAGE) == 0;
}

// v = n copies of value, its whole 2 MB pages advised before they are first
// written (so they are faulted in as huge pages).
template <class T>
void assign_on_huge_pages(std::vector<T>& v, size_t n, const T& value) {
    v.reserve(n);  // allocated, not yet written
    advise_huge_pages(v.data(), n * sizeof(T));
    v.assign(n, value);
}

template <class T>
struct HugePageAllocator {
    using value_type = T;
    static constexpr size_t kHugePage = kHugePageBytes;

    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) {}

    T* allocate(size_t n) {
        const size_t bytes = n * sizeof(T);
        if (bytes < kHugePage) return static_cast<T*>(::operator new(bytes, std::align_val_t(alignof(T))));
        const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
        void* p = std::aligned_alloc(kHugePage, rounded);
        if (!p) throw std::bad_alloc();
        madvise(p, rounded, MADV_HUGEPAGE);
        return static_cast<T*>(p);
    }
    void deallocate(T* p, size_t n) {
        if (n * sizeof(T) < kHugePage) ::operator delete(p, std::align_val_t(alignof(T)));
        else std::free(p);
    }
};

template <class T, class U>
bool operator==(const HugePageAllocator<T>&, const HugePageAllocator<U>&) { return true; }
template <class T, class U>
bool operator!=(const HugePageAllocator<T>&, const HugePageAllocator<U>&) { return false; }

}  // namespace snowfx::render
