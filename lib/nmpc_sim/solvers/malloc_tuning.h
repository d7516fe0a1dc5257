#pragma once
// TuneMallocForRepeatedSolves: process-wide glibc allocator settings for a
// program that solves many NLPs in a row (a closed loop, a sweep point).
//
// Ipopt and MUMPS allocate and free their work arrays at every solve (and
// MUMPS at every factorisation). With glibc's defaults, freeing the top of
// the heap returns it to the system (brk) and large blocks are mmap'ed and
// unmapped each time, so every solve pays for fresh pages again (page
// faults, brk and munmap). This keeps freed memory instead: trim only
// above 256 MB, grow the heap in 16 MB steps, serve blocks below 64 MB from
// the heap.
//
// It changes the allocator of the whole process, so the library never calls
// it; applications opt in (nmpc-sim does, first thing in main). Idempotent.

namespace nmpc {

void TuneMallocForRepeatedSolves();

}  // namespace nmpc
