// Numbers of Emulators.Query <-> Eigen matrices: the packed layout (one
// flat repeated double, row after row) and the nested one (v1::Row).
#ifndef ROBOEMU_API_QUERY_CONVERSIONS_H_
#define ROBOEMU_API_QUERY_CONVERSIONS_H_

#include <google/protobuf/repeated_field.h>

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/base/eigen.h"
#include "roboemu/v1/types.pb.h"

namespace roboemu::api {

// Returns rows as a rows x `width` matrix; InvalidArgument naming
// `path`[row] for a wrong width or a non-finite value.
absl::StatusOr<MatrixXd> MatrixFromRows(
    const google::protobuf::RepeatedPtrField<v1::Row>& rows, int width,
    absl::string_view path);
// Appends each row of `matrix` to `rows`.
void MatrixToRows(const MatrixXd& matrix,
                  google::protobuf::RepeatedPtrField<v1::Row>* rows);
// Appends one row holding `matrix` flattened row by row (a Jacobian's
// d output / d input, outputs major).
void MatrixToFlatRow(const MatrixXd& matrix,
                     google::protobuf::RepeatedPtrField<v1::Row>* rows);

// Returns `values` as a rows x `width` matrix; InvalidArgument naming
// `path` for a count other than rows * width or a non-finite value
// ("packed[7]").
absl::StatusOr<MatrixXd> MatrixFromPacked(
    const google::protobuf::RepeatedField<double>& values, int64_t rows,
    int width, absl::string_view path);
// The same as a `width` x rows matrix, one column per row: the packed
// values as they are (TrainedEmulator::QueryColumns' layout).
absl::StatusOr<MatrixXd> ColumnsFromPacked(
    const google::protobuf::RepeatedField<double>& values, int64_t rows,
    int width, absl::string_view path);
// Appends `count` rows of `matrix` from `first`, row after row.
void MatrixToPacked(const MatrixXd& matrix, Eigen::Index first,
                    Eigen::Index count,
                    google::protobuf::RepeatedField<double>* values);
// Appends `count` columns of `columns` from `first`, each as a packed row
// (one copy of contiguous memory).
void ColumnsToPacked(const MatrixXd& columns, Eigen::Index first,
                     Eigen::Index count,
                     google::protobuf::RepeatedField<double>* values);
// Appends `count` matrices of `matrices` from `first`, each flattened row
// by row (a Jacobian's d output / d input, outputs major).
void MatricesToPacked(const std::vector<MatrixXd>& matrices, size_t first,
                      size_t count,
                      google::protobuf::RepeatedField<double>* values);

}  // namespace roboemu::api

#endif  // ROBOEMU_API_QUERY_CONVERSIONS_H_
