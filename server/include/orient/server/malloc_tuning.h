// glibc malloc settings for a process that allocates and frees the same large message
// buffers over and over (orientd, and in the benchmarks the echo baseline and the load
// client, so that the comparison stays fair).
//
// glibc's defaults serve a block of 128 KiB or more with mmap (the threshold then adapts
// upward, but only after a free) and return memory to the kernel whenever 128 KiB lie free at
// the top of the heap. A 4,096-quaternion message holds 128 KiB of doubles, so each one could
// cost an mmap, page faults and an munmap, or a trim and a regrow. Fixed thresholds keep such
// blocks in the heap for reuse; what a process keeps beyond its live data is bounded by
// kTrimThreshold per malloc arena. docs/performance.md has the measurements.
#ifndef ORIENT_SERVER_MALLOC_TUNING_H_
#define ORIENT_SERVER_MALLOC_TUNING_H_

#include <malloc.h>

namespace orient::server {

inline constexpr int kMmapThreshold = 16 << 20;  // the largest default message is 16 MiB
inline constexpr int kTrimThreshold = 32 << 20;
inline constexpr int kTopPad = 4 << 20;

// Returns false if glibc refused a setting (the defaults then stay, which is only slower).
inline bool TuneMallocForMessages() {
  bool ok = mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1;
  ok &= mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
  ok &= mallopt(M_TOP_PAD, kTopPad) == 1;
  return ok;
}

}  // namespace orient::server

#endif  // ORIENT_SERVER_MALLOC_TUNING_H_
