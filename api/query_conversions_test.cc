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

}  // namespace
}  // namespace roboemu::api
