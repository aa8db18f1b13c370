#include "api/text_fields.h"

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "roboemu/v1/emulators.pb.h"
#include "roboemu/v1/trainer.pb.h"
#include "tests/testing/status_matchers.h"

namespace roboemu::api {
namespace {

using ::roboemu::testing::IsOk;
using ::roboemu::testing::StatusIs;

TEST(TextFieldsTest, AcceptsPrintableUtf8UpToTheLimit) {
  EXPECT_THAT(CheckText("", "name", 4), IsOk());
  EXPECT_THAT(CheckText("abcd", "name", 4), IsOk());
  // "é" (2 bytes), "€" (3), "𝄞" (4), and a space.
  EXPECT_THAT(CheckText("\xc3\xa9 \xe2\x82\xac \xf0\x9d\x84\x9e", "name", 64),
              IsOk());
}

TEST(TextFieldsTest, RejectsTooLongTextNamingTheField) {
  EXPECT_THAT(CheckText("abcde", "display_name", 4),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "display_name: must be at most 4 bytes, got 5"));
}

TEST(TextFieldsTest, RejectsControlCharacters) {
  EXPECT_THAT(CheckText(std::string("a\0b", 3), "display_name", 64),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "display_name: must be printable UTF-8, got U+0000 at "
                       "byte 1"));
  EXPECT_THAT(CheckText("two\nlines", "preset", 64),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "preset: must be printable UTF-8, got U+000A at byte "
                       "3"));
  EXPECT_THAT(CheckText("tab\t", "x", 64),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "x: must be printable UTF-8, got U+0009 at byte 3"));
  EXPECT_THAT(CheckText("del\x7f", "x", 64),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "x: must be printable UTF-8, got U+007F at byte 3"));
  // U+0085 (NEL), a C1 control, encoded as C2 85.
  EXPECT_THAT(CheckText("\xc2\x85", "x", 64),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "x: must be printable UTF-8, got U+0085 at byte 0"));
}

TEST(TextFieldsTest, RejectsMalformedUtf8) {
  for (const char* bad : {"\xff", "\xc3", "\xc3(", "\xc0\xaf", "\xed\xa0\x80",
                          "\xf4\x90\x80\x80", "\x80"}) {
    EXPECT_THAT(CheckText(bad, "name", 64),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         ::testing::StartsWith("name: must be valid UTF-8")))
        << bad;
  }
  EXPECT_THAT(CheckText("ok\xff", "name", 64),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "name: must be valid UTF-8, got byte 0xff at byte 2"));
}

TEST(TextFieldsTest, CheckIdNeedsANonEmptyShortId) {
  EXPECT_THAT(CheckId("job-1", "job_id"), IsOk());
  EXPECT_THAT(CheckId("", "job_id"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "job_id: must not be empty"));
  EXPECT_THAT(CheckId(std::string(65, 'j'), "job_id"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "job_id: must be at most 64 bytes, got 65"));
}

TEST(TextFieldsTest, CheckTextFieldsLimitsEachFieldByItsName) {
  v1::StartJobRequest request;
  request.set_display_name(std::string(256, 'd'));
  request.set_preset(std::string(64, 'p'));
  request.mutable_custom_emulator()->set_name(std::string(64, 'n'));
  EXPECT_THAT(CheckTextFields(request, ""), IsOk());
  request.set_display_name(std::string(257, 'd'));
  EXPECT_THAT(CheckTextFields(request, ""),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "display_name: must be at most 256 bytes, got 257"));
  request.set_display_name("d");
  request.set_preset(std::string(65, 'p'));
  EXPECT_THAT(CheckTextFields(request, ""),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "preset: must be at most 64 bytes, got 65"));
  request.set_preset("p");
  request.mutable_custom_emulator()->mutable_environment()->set_name("a\nb");
  EXPECT_THAT(CheckTextFields(request, ""),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "custom_emulator.environment.name: must be printable "
                       "UTF-8, got U+000A at byte 1"));
  v1::ListModelsRequest list;
  list.set_page_token(std::string(129, 't'));
  EXPECT_THAT(CheckTextFields(list, "request"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "request.page_token: must be at most 128 bytes, got "
                       "129"));
  // A model's text is not a name.
  v1::ImportModelRequest import;
  import.set_serialized("roboemu-emulator 1\n" + std::string(100, 'x'));
  EXPECT_THAT(CheckTextFields(import, ""), IsOk());
}

TEST(TextFieldsTest, ClampTextCutsAtACharacterBoundary) {
  EXPECT_EQ(ClampText("abc", 5), "abc");
  EXPECT_EQ(ClampText("abcdef", 3), "abc");
  // "é" is 2 bytes: cutting at 2 would split the second one.
  EXPECT_EQ(ClampText("a\xc3\xa9\xc3\xa9", 4), "a\xc3\xa9");
  EXPECT_EQ(ClampText("a\xc3\xa9\xc3\xa9", 3), "a\xc3\xa9");
  EXPECT_EQ(ClampText("a\xc3\xa9\xc3\xa9", 2), "a");
}

}  // namespace
}  // namespace roboemu::api
