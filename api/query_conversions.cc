#include "api/query_conversions.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "api/field_checks.h"

namespace roboemu::api {

absl::StatusOr<MatrixXd> MatrixFromRows(
    const google::protobuf::RepeatedPtrField<v1::Row>& rows, int width,
    absl::string_view path) {
  MatrixXd matrix(rows.size(), width);
  for (int r = 0; r < rows.size(); ++r) {
    const v1::Row& row = rows.Get(r);
    if (row.values_size() != width) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, "[", r, "]: must have ", width, " values, got ",
                       row.values_size()));
    }
    for (int c = 0; c < width; ++c) {
      const double v = row.values(c);
      if (!std::isfinite(v)) {
        return NonFiniteError(absl::StrCat(path, "[", r, "].values[", c, "]"),
                              v);
      }
      matrix(r, c) = v;
    }
  }
  return matrix;
}

void MatrixToRows(const MatrixXd& matrix,
                  google::protobuf::RepeatedPtrField<v1::Row>* rows) {
  for (Eigen::Index r = 0; r < matrix.rows(); ++r) {
    v1::Row* row = rows->Add();
    row->mutable_values()->Reserve(static_cast<int>(matrix.cols()));
    for (Eigen::Index c = 0; c < matrix.cols(); ++c)
      row->add_values(matrix(r, c));
  }
}

void MatrixToFlatRow(const MatrixXd& matrix,
                     google::protobuf::RepeatedPtrField<v1::Row>* rows) {
  v1::Row* row = rows->Add();
  row->mutable_values()->Reserve(static_cast<int>(matrix.size()));
  for (Eigen::Index r = 0; r < matrix.rows(); ++r) {
    for (Eigen::Index c = 0; c < matrix.cols(); ++c)
      row->add_values(matrix(r, c));
  }
}

}  // namespace roboemu::api
