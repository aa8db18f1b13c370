#include "client/csv.h"

#include <cmath>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace roboemu::client {
namespace {

std::vector<absl::string_view> SplitFields(absl::string_view line) {
  std::vector<absl::string_view> fields = absl::StrSplit(line, ',');
  for (absl::string_view& f : fields) f = absl::StripAsciiWhitespace(f);
  return fields;
}

bool IsBlank(absl::string_view line) {
  return absl::StripAsciiWhitespace(line).empty();
}

}  // namespace

absl::StatusOr<CsvTable> ParseNumericCsv(
    absl::string_view text, const std::vector<std::string>& expected_header) {
  const std::string expected = absl::StrJoin(expected_header, ",");
  std::vector<absl::string_view> lines = absl::StrSplit(text, '\n');
  CsvTable table;
  table.header = expected_header;
  const int cols = static_cast<int>(expected_header.size());
  std::vector<double> values;
  bool have_header = false;
  for (size_t i = 0; i < lines.size(); ++i) {
    absl::string_view line = lines[i];
    absl::ConsumeSuffix(&line, "\r");
    const int line_number = static_cast<int>(i) + 1;
    if (IsBlank(line)) continue;
    const std::vector<absl::string_view> fields = SplitFields(line);
    if (!have_header) {
      for (size_t c = 0; c < fields.size() || c < expected_header.size(); ++c) {
        if (c >= fields.size() || c >= expected_header.size() ||
            fields[c] != expected_header[c]) {
          return absl::InvalidArgumentError(absl::StrFormat(
              "line %d, column %d: expected the header \"%s\", got \"%s\"",
              line_number, c + 1, expected, line));
        }
      }
      have_header = true;
      continue;
    }
    if (static_cast<int>(fields.size()) != cols) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "line %d, column %d: expected %d columns (%s), got %d", line_number,
          std::min<int>(fields.size(), cols) + 1, cols, expected,
          fields.size()));
    }
    for (int c = 0; c < cols; ++c) {
      double v = 0.0;
      if (fields[c].empty() || !absl::SimpleAtod(fields[c], &v)) {
        return absl::InvalidArgumentError(
            absl::StrFormat("line %d, column %d (%s): malformed number \"%s\"",
                            line_number, c + 1, expected_header[c], fields[c]));
      }
      if (!std::isfinite(v)) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "line %d, column %d (%s): must be finite, got \"%s\"", line_number,
            c + 1, expected_header[c], fields[c]));
      }
      values.push_back(v);
    }
    table.line_numbers.push_back(line_number);
  }
  if (!have_header) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "line 1, column 1: missing header \"%s\" (empty input)", expected));
  }
  const int n = static_cast<int>(table.line_numbers.size());
  table.rows.resize(n, cols);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < cols; ++c) table.rows(r, c) = values[r * cols + c];
  }
  return table;
}

std::string FormatNumber(double value) {
  return absl::StrFormat("%.17g", value);
}

std::string FormatNumericCsv(const std::vector<std::string>& header,
                             const Eigen::Ref<const MatrixXd>& rows) {
  std::string out = absl::StrJoin(header, ",");
  out += '\n';
  for (Eigen::Index r = 0; r < rows.rows(); ++r) {
    for (Eigen::Index c = 0; c < rows.cols(); ++c) {
      if (c > 0) out += ',';
      out += FormatNumber(rows(r, c));
    }
    out += '\n';
  }
  return out;
}

}  // namespace roboemu::client
