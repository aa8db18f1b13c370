#include "client/csv.h"

#include <cstdlib>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu::client {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kHeader = {"x", "y", "theta"};

std::string Error(absl::string_view text) {
  auto t = ParseNumericCsv(text, kHeader);
  EXPECT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
  return std::string(t.status().message());
}

TEST(CsvTest, ParsesRows) {
  auto t = ParseNumericCsv("x, y ,theta\r\n1,2,3\r\n\n-0.5,1e-3, 7\n", kHeader);
  ASSERT_TRUE(t.ok()) << t.status();
  ASSERT_EQ(t->rows.rows(), 2);
  EXPECT_EQ(t->rows(0, 2), 3.0);
  EXPECT_EQ(t->rows(1, 0), -0.5);
  EXPECT_EQ(t->rows(1, 1), 1e-3);
  EXPECT_EQ(t->line_numbers[0], 2);
  EXPECT_EQ(t->line_numbers[1], 4);
  auto empty = ParseNumericCsv("x,y,theta\n", kHeader);
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty->rows.rows(), 0);
}

TEST(CsvTest, ErrorsNameLineAndColumn) {
  EXPECT_THAT(Error("x,y,theta\n1,2,3\n1,2x,3\n"),
              HasSubstr("line 3, column 2"));
  EXPECT_THAT(Error("x,y,theta\n1,2\n"), HasSubstr("line 2, column 3"));
  EXPECT_THAT(Error("x,y,theta\n1,2,3,4\n"), HasSubstr("line 2"));
  EXPECT_THAT(Error("x,y,theta\n1,nan,3\n"), HasSubstr("line 2, column 2"));
  EXPECT_THAT(Error("x,y,theta\n1,2,inf\n"), HasSubstr("line 2, column 3"));
  EXPECT_THAT(Error("x,y,theta\n1,,3\n"), HasSubstr("line 2, column 2"));
  // Missing or wrong header.
  EXPECT_THAT(Error("1,2,3\n"), HasSubstr("line 1, column 1"));
  EXPECT_THAT(Error("x,y\n"), HasSubstr("line 1, column 3"));
  EXPECT_THAT(Error(""), HasSubstr("missing header"));
}

TEST(CsvTest, FormatIsExact) {
  MatrixXd m(2, 2);
  m << 0.1, -1.0 / 3.0,  //
      1e-300, 12345678.9;
  const std::string text = FormatNumericCsv({"a", "b"}, m);
  EXPECT_EQ(text.substr(0, 4), "a,b\n");
  EXPECT_THAT(text, HasSubstr("0.10000000000000001,-0.33333333333333331\n"));
  auto back = ParseNumericCsv(text, {"a", "b"});
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->rows, m);
}

}  // namespace
}  // namespace roboemu::client
