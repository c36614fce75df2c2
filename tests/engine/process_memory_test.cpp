// keep_freed_memory (engine/core/process_memory.hpp): an image-sized buffer comes from the heap, not a
// mapping of its own, and once freed it stays with the process, so the next one faults in no pages.
// In a process of its own (tests/CMakeLists.txt): glibc adjusts its thresholds as blocks are freed,
// so another test's allocations would change what the defaults do.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "engine/core/process_memory.hpp"

namespace {

// A block of `bytes`, touched, then freed; returns how many bytes of mappings it added while held.
size_t mapped_while_held(size_t bytes) {
  const size_t before = mallinfo2().hblkhd;
  void* p = std::malloc(bytes);
  if (!p) return 0;
  std::memset(p, 1, bytes);
  const size_t during = mallinfo2().hblkhd;
  std::free(p);
  return during - before;
}

}  // namespace

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
TEST(ProcessMemory, AFreedImageSizedBufferStaysWithTheProcess) {
  // glibc's defaults first: a 4 MiB block is a mapping of its own, handed back when freed (and
  // glibc then raises its thresholds to 4 MiB, and 8 MiB for the trim).
  EXPECT_GE(mapped_while_held(size_t(4) << 20), size_t(4) << 20) << "the default should map a 4 MiB block";
  ASSERT_TRUE(beamgrasp::keep_freed_memory());
  // A 16 MiB block (over what the defaults rose to) now comes from the heap, and once freed it
  // stays there: no trim hands it back.
  constexpr size_t kBytes = size_t(16) << 20;
  EXPECT_EQ(mapped_while_held(kBytes), 0u);
  EXPECT_GE(mallinfo2().fordblks, kBytes) << "the freed block should stay with the process";
}
#endif
