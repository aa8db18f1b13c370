// Fuzzes TrainedEmulator::Parse, the reader of imported and stored model
// text. Each input is parsed as given and once more with its checksum line
// recomputed, so mutations reach the fields behind the checksum. Property:
// whatever parses serializes to text that parses again and serializes to
// the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"
#include "core/emulator/trained_emulator.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

// FNV-1a 64, the checksum of the text format (docs/model-format.md): the
// published offset basis from version 4, another one before.
uint64_t Fnv1a(absl::string_view text) {
  uint64_t h = absl::StartsWith(text, "roboemu-emulator 4\n")
                   ? 14695981039346656037ULL
                   : 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

// Returns `text` without its last checksum line (if any) plus a correct
// one for what remains.
std::string WithValidChecksum(absl::string_view text) {
  const size_t pos = text.rfind("\nchecksum ");
  std::string body(pos == absl::string_view::npos ? text
                                                  : text.substr(0, pos + 1));
  if (!body.empty() && body.back() != '\n') body += '\n';
  return body + absl::StrFormat("checksum %016x\n", Fnv1a(body));
}

void CheckRoundTrip(absl::string_view text) {
  absl::StatusOr<std::shared_ptr<const roboemu::TrainedEmulator>> parsed =
      roboemu::TrainedEmulator::Parse(text);
  if (!parsed.ok()) return;
  const std::string once = (*parsed)->Serialize();
  absl::StatusOr<std::shared_ptr<const roboemu::TrainedEmulator>> reparsed =
      roboemu::TrainedEmulator::Parse(once);
  ROBOEMU_FUZZ_CHECK(reparsed.ok(), reparsed.status().ToString().c_str());
  ROBOEMU_FUZZ_CHECK((*reparsed)->Serialize() == once,
                     "Serialize(Parse(Serialize(x))) != Serialize(x)");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const absl::string_view text(reinterpret_cast<const char*>(data), size);
  CheckRoundTrip(text);
  CheckRoundTrip(WithValidChecksum(text));
  return 0;
}
