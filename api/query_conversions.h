// Rows of numbers (v1::Row) <-> Eigen matrices, for Emulators.Query.
#ifndef ROBOEMU_API_QUERY_CONVERSIONS_H_
#define ROBOEMU_API_QUERY_CONVERSIONS_H_

#include <google/protobuf/repeated_field.h>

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

}  // namespace roboemu::api

#endif  // ROBOEMU_API_QUERY_CONVERSIONS_H_
