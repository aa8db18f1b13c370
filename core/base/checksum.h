// The FNV-1a 64-bit checksum that the model text
// (core/emulator/trained_emulator.h) and checkpoints
// (core/training/checkpoint.h) end with: it catches truncation and corruption
// in storage, not tampering.
#ifndef ROBOEMU_CORE_BASE_CHECKSUM_H_
#define ROBOEMU_CORE_BASE_CHECKSUM_H_

#include <cstdint>

#include "absl/strings/string_view.h"

namespace roboemu {

// FNV-1a's standard 64-bit offset basis.
inline constexpr uint64_t kFnv1aOffsetBasis = 0xcbf29ce484222325ULL;

inline uint64_t Fnv1a64(absl::string_view bytes,
                        uint64_t basis = kFnv1aOffsetBasis) {
  uint64_t hash = basis;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

}  // namespace roboemu

#endif  // ROBOEMU_CORE_BASE_CHECKSUM_H_
