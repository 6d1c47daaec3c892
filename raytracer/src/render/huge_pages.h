// Allocator for large arrays read at random during the render (a static
// mesh's hit records: 64 bytes per triangle, 56 MB for the dragon): arrays
// of 2 MB or more are 2 MB aligned and advised onto transparent huge pages
// (MADV_HUGEPAGE; the system default here is "madvise"), so a random read
// costs a cache miss but rarely a TLB miss and page walk as well, and the
// array is faulted in 2 MB at a time when it is built. Smaller arrays, or a
// system without THP, get ordinary pages: the advice is only a hint.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <new>

namespace snowfx::render {

template <class T>
struct HugePageAllocator {
    using value_type = T;
    static constexpr size_t kHugePage = size_t(2) << 20;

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
