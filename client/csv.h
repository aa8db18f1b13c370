// Numeric CSV for the offline subcommands: a header line, then one row of
// finite numbers per line.
#ifndef ROBOEMU_CLIENT_CSV_H_
#define ROBOEMU_CLIENT_CSV_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/base/eigen.h"

namespace roboemu::client {

// A parsed numeric table: one row per data line.
struct CsvTable {
  std::vector<std::string> header;
  MatrixXd rows;                  // rows x header.size()
  std::vector<int> line_numbers;  // 1-based source line of each row
};

// Parses `text`: the first non-blank line must be exactly
// `expected_header` (names separated by commas, whitespace around a name
// ignored); every further non-blank line must hold expected_header.size()
// finite numbers. Accepts LF or CRLF line ends. Returns InvalidArgument
// naming the line and column ("line 3, column 2: malformed number \"1.2x\"")
// on any error.
absl::StatusOr<CsvTable> ParseNumericCsv(
    absl::string_view text, const std::vector<std::string>& expected_header);

// Returns the header line, then one line per row, every number "%.17g"
// (exact: parsing it gives back the same double).
std::string FormatNumericCsv(const std::vector<std::string>& header,
                             const Eigen::Ref<const MatrixXd>& rows);

// Formats one double as "%.17g".
std::string FormatNumber(double value);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_CSV_H_
