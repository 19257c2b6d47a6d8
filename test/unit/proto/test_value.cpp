#include <doctest/doctest.h>

#include "actionpool/proto/value.hpp"

using namespace actionpool::proto;

TEST_CASE("value types parse with the thesis' spellings") {
  CHECK(parse_value_type("Double") == ValueType::Double);
  CHECK(parse_value_type("Float") == ValueType::Double);
  CHECK(parse_value_type("Integer") == ValueType::Integer);
  CHECK(parse_value_type("Int") == ValueType::Integer);
  CHECK(parse_value_type("String") == ValueType::String);
  CHECK(parse_value_type("Unknown") == ValueType::Unknown);
  CHECK_FALSE(parse_value_type("Banana"));
}

TEST_CASE("values convert between types and refuse what does not parse") {
  CHECK(Value::parse(ValueType::Integer, " 5 ")->as_int() == 5);
  CHECK_FALSE(Value::parse(ValueType::Integer, "5.5x"));
  CHECK(Value::parse(ValueType::Double, "1.25")->as_double() == doctest::Approx(1.25));
  CHECK_FALSE(Value::parse(ValueType::Double, "nan"));
  CHECK(Value("12").as_int() == 12);
  CHECK(Value(2.0).as_int() == 2);
  CHECK_FALSE(Value().as_int());
  CHECK(Value(std::int64_t{0}).truthy() == false);
  CHECK(Value("false").truthy() == false);
  CHECK(Value("yes").truthy() == true);
}

TEST_CASE("number lists tolerate spaces and commas") {
  CHECK(parse_number_list("0.5, 0.3, 0.4") == std::vector<double>{0.5, 0.3, 0.4});
  CHECK(parse_number_list(" 1 2,3 ") == std::vector<double>{1, 2, 3});
  CHECK(parse_number_list("")->empty());
  CHECK_FALSE(parse_number_list("1, two"));
}
