// Fuzzes the CLI's numeric CSV reader (client/csv.h). The first byte picks
// the expected header: one the CLI uses, or the input's own first line (so
// mutations spend their time on the numbers). Property: a table that parses
// formats to CSV that parses back to the same values, bit for bit.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "client/csv.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using roboemu::client::CsvTable;

// Returns the header ParseNumericCsv accepts for `text`'s first non-blank
// line, or an empty vector if there is none.
std::vector<std::string> OwnHeader(absl::string_view text) {
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    if (absl::StripAsciiWhitespace(line).empty()) continue;
    absl::ConsumeSuffix(&line, "\r");
    std::vector<std::string> header;
    for (absl::string_view field : absl::StrSplit(line, ',')) {
      header.emplace_back(absl::StripAsciiWhitespace(field));
    }
    return header;
  }
  return {};
}

std::vector<std::string> PickHeader(uint8_t selector, absl::string_view text) {
  switch (selector % 4) {
    case 0:
      return {"x", "y", "theta"};
    case 1:
      return {"go", "turn", "angle"};
    case 2:
      return {"x", "y", "theta", "obstacle_x", "obstacle_y", "obstacle_theta"};
    default:
      return OwnHeader(text);
  }
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const absl::string_view text(reinterpret_cast<const char*>(data) + 1,
                               size - 1);
  const std::vector<std::string> header = PickHeader(data[0], text);
  if (header.empty()) return 0;
  absl::StatusOr<CsvTable> table =
      roboemu::client::ParseNumericCsv(text, header);
  if (!table.ok()) return 0;
  ROBOEMU_FUZZ_CHECK(table->rows.cols() == static_cast<int>(header.size()),
                     "column count differs from the header");
  ROBOEMU_FUZZ_CHECK(
      table->rows.rows() == static_cast<int>(table->line_numbers.size()),
      "one line number per row");
  const std::string formatted =
      roboemu::client::FormatNumericCsv(header, table->rows);
  absl::StatusOr<CsvTable> again =
      roboemu::client::ParseNumericCsv(formatted, header);
  ROBOEMU_FUZZ_CHECK(again.ok(), again.status().ToString().c_str());
  ROBOEMU_FUZZ_CHECK(again->rows.rows() == table->rows.rows() &&
                         again->rows.cols() == table->rows.cols(),
                     "re-read table has another shape");
  for (Eigen::Index r = 0; r < table->rows.rows(); ++r) {
    for (Eigen::Index c = 0; c < table->rows.cols(); ++c) {
      ROBOEMU_FUZZ_CHECK(SameBits(table->rows(r, c), again->rows(r, c)),
                         "a value re-reads differently");
    }
  }
  return 0;
}
