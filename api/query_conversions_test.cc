#include "api/query_conversions.h"

#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::api {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::StartsWith;

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(MatrixFromRowsTest, RejectsWrongWidthAndNonFiniteNamingTheRow) {
  google::protobuf::RepeatedPtrField<v1::Row> rows;
  for (int r = 0; r < 2; ++r) {
    v1::Row* row = rows.Add();
    for (int c = 0; c < 3; ++c) row->add_values(r * 10 + c);
  }
  auto matrix = MatrixFromRows(rows, 3, "inputs");
  ASSERT_THAT(matrix, IsOk());
  EXPECT_EQ(matrix->rows(), 2);
  EXPECT_EQ((*matrix)(1, 2), 12.0);
  rows.Mutable(1)->add_values(1.0);
  EXPECT_THAT(MatrixFromRows(rows, 3, "inputs"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "inputs[1]: must have 3 values, got 4"));
  rows.Mutable(1)->mutable_values()->RemoveLast();
  rows.Mutable(0)->set_values(2, kInf);
  EXPECT_THAT(MatrixFromRows(rows, 3, "inputs"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       StartsWith("inputs[0].values[2]: must be finite")));
}

TEST(MatrixToRowsTest, OneRowPerMatrixRowOrOneFlatRowOutputsMajor) {
  MatrixXd matrix(2, 3);
  matrix << 1, 2, 3, 4, 5, 6;
  google::protobuf::RepeatedPtrField<v1::Row> rows;
  MatrixToRows(matrix, &rows);
  ASSERT_EQ(rows.size(), 2);
  EXPECT_THAT(rows.Get(1).values(), ElementsAre(4, 5, 6));
  auto back = MatrixFromRows(rows, 3, "rows");
  ASSERT_THAT(back, IsOk());
  EXPECT_EQ(*back, matrix);
  MatrixToFlatRow(matrix, &rows);
  ASSERT_EQ(rows.size(), 3);
  EXPECT_THAT(rows.Get(2).values(), ElementsAre(1, 2, 3, 4, 5, 6));
}

// Row after row (rows x width) or one column per row (width x rows), the
// same checks and messages.
TEST(FromPackedTest, ReadsBothLayoutsAndNamesTheBadValue) {
  MatrixXd rows(2, 3);
  rows << 0, 1, 2, 3, 4, 5;
  struct Case {
    absl::StatusOr<MatrixXd> (*read)(
        const google::protobuf::RepeatedField<double>&, int64_t, int,
        absl::string_view);
    MatrixXd expected;
  };
  for (const Case& c : {Case{&MatrixFromPacked, rows},
                        Case{&ColumnsFromPacked, rows.transpose()}}) {
    google::protobuf::RepeatedField<double> values;
    for (int i = 0; i < 6; ++i) values.Add(i);
    auto matrix = c.read(values, 2, 3, "packed");
    ASSERT_THAT(matrix, IsOk());
    EXPECT_EQ(*matrix, c.expected);
    EXPECT_THAT(c.read(values, 3, 3, "packed"),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         "packed: must hold row_count x 3 = 9 values, got 6"));
    values.Set(4, kInf);
    EXPECT_THAT(c.read(values, 2, 3, "packed"),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         StartsWith("packed[4]: must be finite")));
  }
}

TEST(ColumnsToPackedTest, ColumnsFromAnOffsetAsRows) {
  MatrixXd columns(2, 3);
  columns << 1, 3, 5, 2, 4, 6;
  google::protobuf::RepeatedField<double> values;
  values.Add(-1);
  ColumnsToPacked(columns, 1, 2, &values);
  EXPECT_THAT(values, ElementsAre(-1, 3, 4, 5, 6));
}

TEST(MatrixToPackedTest, RowsAndMatricesRowMajorFromAnOffset) {
  MatrixXd matrix(3, 2);
  matrix << 1, 2, 3, 4, 5, 6;
  google::protobuf::RepeatedField<double> values;
  MatrixToPacked(matrix, 1, 2, &values);
  EXPECT_THAT(values, ElementsAre(3, 4, 5, 6));
  MatrixXd other(1, 2);
  other << 7, 8;
  values.Clear();
  MatricesToPacked({other, matrix}, 1, 1, &values);
  EXPECT_THAT(values, ElementsAre(1, 2, 3, 4, 5, 6));
  values.Clear();
  MatricesToPacked({other, matrix}, 0, 2, &values);
  EXPECT_THAT(values, ElementsAre(7, 8, 1, 2, 3, 4, 5, 6));
}

}  // namespace
}  // namespace roboemu::api
