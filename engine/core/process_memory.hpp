// The process keeps the memory it frees. By default glibc hands a freed block of 128 KiB or more
// back to the kernel (it was its own mapping) and trims the heap's top once 128 KiB lie free there,
// so the next image-sized buffer (a 640 x 480 view is 300 KiB grey, 1.2 MiB as floats) is faulted
// in again a 4 KiB page at a time. On this kind of virtual machine each fault costs microseconds
// (engine/core/huge_pages.hpp): the one-thread silhouette benchmark spent a quarter of its time in page
// faults, and the time after the last laser frame (BM_LatencyAfterLastFrame) was a third longer.
// Blocks under 32 MiB (glibc's largest threshold) come from the heap, and up to 256 MiB of it stays
// with the process once freed; the larger per-run arrays are HugePageAllocator's. The programs
// (beamgrasp, beamgrasp_bench) call this first; a library user may or may not want it.
#pragma once

namespace beamgrasp {

// False where the C library has no such settings (not glibc) or refused them.
bool keep_freed_memory();

}  // namespace beamgrasp
