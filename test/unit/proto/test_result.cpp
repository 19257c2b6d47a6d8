// The one error vocabulary: Result<T>, Status, and the code table shared by the wire and HTTP.
#include <doctest/doctest.h>

#include <set>
#include <string>

#include "actionpool/proto/result.hpp"

using namespace actionpool::proto;

namespace {
Result<int> half(int x) {
  if (x % 2) return make_error(ErrorCode::InvalidArgument, "odd: " + std::to_string(x), "test");
  return x / 2;
}
Status check_positive(int x) {
  if (x <= 0) return make_error(ErrorCode::InvalidArgument, "not positive");
  return {};
}
}  // namespace

TEST_CASE("Result holds a value or an error, and says which with ok()") {
  Result<int> good = half(8);
  REQUIRE(good.ok());
  CHECK(good.value() == 4);
  CHECK(*good == 4);
  CHECK_THROWS_AS((void)good.error(), std::logic_error);

  Result<int> bad = half(7);
  REQUIRE(!bad.ok());
  CHECK(bad.error().code == ErrorCode::InvalidArgument);
  CHECK(bad.error().message == "odd: 7");
  CHECK(bad.error().source == "test");
  CHECK(bad.value_or(-1) == -1);
  CHECK_THROWS_WITH_AS((void)bad.value(), "value of a failed Result: odd: 7", std::logic_error);
}

TEST_CASE("Status: success is ok(), a failure carries its error") {
  CHECK(check_positive(3).ok());
  Status s = check_positive(0);
  REQUIRE(!s.ok());
  CHECK(s.error().message == "not positive");
  CHECK_THROWS_AS((void)check_positive(1).error(), std::logic_error);
}

TEST_CASE("every error code has a unique wire name that parses back, and an HTTP status") {
  std::set<std::string_view> names;
  for (int i = 0; i <= static_cast<int>(ErrorCode::RateLimited); ++i) {
    const auto code = static_cast<ErrorCode>(i);
    const std::string_view name = to_string(code);
    CHECK(names.insert(name).second);
    REQUIRE(error_code_from_string(name).has_value());
    CHECK(*error_code_from_string(name) == code);
    CHECK(http_status(code) >= 400);
    CHECK(http_status(code) < 600);
  }
  CHECK(to_string(ErrorCode::InvalidArgument) == "bad_request");
  CHECK(to_string(ErrorCode::NotFound) == "not_found");
  CHECK(http_status(ErrorCode::NotFound) == 404);
  CHECK(http_status(ErrorCode::Unavailable) == 503);
  CHECK(http_status(ErrorCode::Unauthorized) == 401);
  CHECK(!error_code_from_string("no_such_code").has_value());
}
