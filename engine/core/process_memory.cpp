#include "engine/core/process_memory.hpp"

#include <cstdlib>  // defines __GLIBC__ where the C library is glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace beamgrasp {

bool keep_freed_memory() {
#if defined(__GLIBC__)
  // Setting either one fixes both (glibc stops adjusting them itself), so both are set.
  const bool mapped = mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
  const bool trimmed = mallopt(M_TRIM_THRESHOLD, 256 << 20) == 1;
  return mapped && trimmed;
#else
  return false;
#endif
}

}  // namespace beamgrasp
