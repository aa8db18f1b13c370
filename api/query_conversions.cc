#include "api/query_conversions.h"

#include <algorithm>
#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "api/field_checks.h"
#include "core/base/status_macros.h"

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

absl::StatusOr<MatrixXd> ColumnsFromPacked(
    const google::protobuf::RepeatedField<double>& values, int64_t rows,
    int width, absl::string_view path) {
  if (rows < 0 || values.size() != rows * width) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": must hold row_count x ", width, " = ",
                     rows * width, " values, got ", values.size()));
  }
  const Eigen::Map<const MatrixXd> columns(values.data(), width, rows);
  if (!columns.allFinite()) {
    for (int i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values.Get(i))) {
        return NonFiniteError(absl::StrCat(path, "[", i, "]"), values.Get(i));
      }
    }
  }
  return MatrixXd(columns);
}

absl::StatusOr<MatrixXd> MatrixFromPacked(
    const google::protobuf::RepeatedField<double>& values, int64_t rows,
    int width, absl::string_view path) {
  ASSIGN_OR_RETURN(const MatrixXd columns,
                   ColumnsFromPacked(values, rows, width, path));
  return MatrixXd(columns.transpose());
}

void ColumnsToPacked(const MatrixXd& columns, Eigen::Index first,
                     Eigen::Index count,
                     google::protobuf::RepeatedField<double>* values) {
  const int added = static_cast<int>(count * columns.rows());
  values->Reserve(values->size() + added);
  const double* from = columns.data() + first * columns.rows();
  std::copy(from, from + added, values->AddNAlreadyReserved(added));
}

void MatrixToPacked(const MatrixXd& matrix, Eigen::Index first,
                    Eigen::Index count,
                    google::protobuf::RepeatedField<double>* values) {
  const int added = static_cast<int>(count * matrix.cols());
  values->Reserve(values->size() + added);
  // Row after row: a column-major cols x count map of the new values.
  Eigen::Map<MatrixXd>(values->AddNAlreadyReserved(added), matrix.cols(),
                       count) = matrix.middleRows(first, count).transpose();
}

void MatricesToPacked(const std::vector<MatrixXd>& matrices, size_t first,
                      size_t count,
                      google::protobuf::RepeatedField<double>* values) {
  for (size_t i = first; i < first + count; ++i) {
    MatrixToPacked(matrices[i], 0, matrices[i].rows(), values);
  }
}

void MatrixToFlatRow(const MatrixXd& matrix,
                     google::protobuf::RepeatedPtrField<v1::Row>* rows) {
  MatrixToPacked(matrix, 0, matrix.rows(), rows->Add()->mutable_values());
}

}  // namespace roboemu::api
