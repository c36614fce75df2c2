// An allocator for the large per-run arrays (beam intervals: 30 MB at 0.5 mm beams; the mesh
// field: 57 MB). On this kind of virtual machine the first touch of each 4 KiB page costs about
// 10 us (measured: copying 30 MB of fresh beam data took 80 ms), so blocks of 4 MiB or more are
// aligned to 2 MiB and marked for transparent huge pages (madvise; the kernel's default mode here),
// which cuts the faults 512-fold. Smaller blocks, and kernels without huge pages, behave as
// std::allocator does.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#include <sys/mman.h>

namespace beamgrasp {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t(2) << 20;  // 2 MiB
  static constexpr std::size_t kThreshold = std::size_t(4) << 20;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kThreshold) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (!p) throw std::bad_alloc();
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure leaves ordinary pages
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) {
    if (n * sizeof(T) < kThreshold) ::operator delete(p);
    else std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const { return false; }
};

}  // namespace beamgrasp
