// gMock matchers for absl::Status and absl::StatusOr (Abseil 20220623 ships
// none): EXPECT_THAT(status, IsOk());
// EXPECT_THAT(result, StatusIs(absl::StatusCode::kNotFound, HasSubstr("job")));
#ifndef ROBOEMU_TESTS_TESTING_STATUS_MATCHERS_H_
#define ROBOEMU_TESTS_TESTING_STATUS_MATCHERS_H_

#include <ostream>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/base/status_macros.h"
#include "gmock/gmock.h"

namespace roboemu::testing {
namespace internal {

inline const absl::Status& GetStatus(const absl::Status& status) {
  return status;
}
template <typename T>
const absl::Status& GetStatus(const absl::StatusOr<T>& status_or) {
  return status_or.status();
}

template <typename StatusType>
class StatusIsMatcherImpl : public ::testing::MatcherInterface<StatusType> {
 public:
  StatusIsMatcherImpl(absl::StatusCode code,
                      ::testing::Matcher<const std::string&> message)
      : code_(code), message_(std::move(message)) {}

  void DescribeTo(std::ostream* os) const override {
    *os << "has code " << absl::StatusCodeToString(code_)
        << " and a message that ";
    message_.DescribeTo(os);
  }

  bool MatchAndExplain(
      StatusType value,
      ::testing::MatchResultListener* listener) const override {
    const absl::Status& status = GetStatus(value);
    *listener << "whose status is " << status;
    if (status.code() != code_) return false;
    return message_.MatchAndExplain(std::string(status.message()), listener);
  }

 private:
  absl::StatusCode code_;
  ::testing::Matcher<const std::string&> message_;
};

class StatusIsMatcher {
 public:
  StatusIsMatcher(absl::StatusCode code,
                  ::testing::Matcher<const std::string&> message)
      : code_(code), message_(std::move(message)) {}

  template <typename StatusType>
  operator ::testing::Matcher<StatusType>() const {  // NOLINT
    return ::testing::Matcher<StatusType>(
        new StatusIsMatcherImpl<const StatusType&>(code_, message_));
  }

 private:
  absl::StatusCode code_;
  ::testing::Matcher<const std::string&> message_;
};

}  // namespace internal

// Matches an absl::Status or StatusOr whose code is `code` and whose message
// matches `message`.
inline internal::StatusIsMatcher StatusIs(
    absl::StatusCode code, ::testing::Matcher<const std::string&> message) {
  return internal::StatusIsMatcher(code, std::move(message));
}
inline internal::StatusIsMatcher StatusIs(absl::StatusCode code) {
  return StatusIs(code, ::testing::_);
}

// Matches an OK absl::Status or StatusOr.
MATCHER(IsOk, "is OK") {
  const absl::Status& status = internal::GetStatus(arg);
  *result_listener << "whose status is " << status;
  return status.ok();
}

// Asserts that a StatusOr is OK and moves its value into `lhs`.
#define ROBOEMU_ASSERT_OK_AND_ASSIGN(lhs, rexpr) \
  ROBOEMU_ASSERT_OK_AND_ASSIGN_IMPL_(            \
      ROBOEMU_STATUS_CONCAT_(roboemu_assert_statusor_, __LINE__), lhs, rexpr)
#define ROBOEMU_ASSERT_OK_AND_ASSIGN_IMPL_(statusor, lhs, rexpr) \
  auto statusor = (rexpr);                                       \
  ASSERT_TRUE(statusor.ok()) << statusor.status();               \
  lhs = std::move(statusor).value()

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_STATUS_MATCHERS_H_
