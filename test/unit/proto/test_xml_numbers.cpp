// Bad numbers in an Action file are refused at load with file:line (issue 12, point 10): a
// negative or non-finite time mean or variance, a learning weight outside (0, 1], a non-finite
// location, tolerance or priority. The loader held this already (non-finite text is not a number
// for it); this guards it. The engine refuses the same at add (test_pool_audit.cpp), for Actions
// built in code or received from another pool.
#include <doctest/doctest.h>

#include <string>

#include "actionpool/proto/xml.hpp"

using namespace actionpool::proto;

namespace {
const Diagnostic* first_err(const Diagnostics& d) {
  for (const auto& item : d.items)
    if (item.severity == Diagnostic::Severity::Error) return &item;
  return nullptr;
}
}  // namespace

TEST_CASE("an Action file with a non-finite or negative number is refused with file and line") {
  struct Case {
    std::string attribute, value;
  };
  for (const Case& c : {Case{"time", "-100, 1"}, Case{"time", "nan, 1"}, Case{"time", "inf, 1"}, Case{"time", "1, -2"},
                        Case{"time", "1, nan"}, Case{"lambda", "nan"}, Case{"lambda", "0"}, Case{"lambda", "1.5"},
                        Case{"lambda", "inf"}, Case{"location", "nan, 0"}, Case{"location", "0, inf"},
                        Case{"sigma", "nan, 0.1"}, Case{"priority", "nan"}, Case{"priority", "-inf"}}) {
    CAPTURE(c.attribute);
    CAPTURE(c.value);
    const std::string xml = "<Action name=\"A\"\n objectID=\"1\"\n " + c.attribute + "=\"" + c.value + "\">\n<Plan/></Action>";
    const auto a = parse_action(xml, "A.xml");
    CHECK_FALSE(a);
    const Diagnostic* e = first_err(a.diagnostics);
    REQUIRE(e);
    CHECK(e->str().rfind("A.xml:3: error: attribute '" + c.attribute + "'", 0) == 0);
  }
}
