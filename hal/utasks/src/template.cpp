// Template: the thesis' PS_uTaskTemplate (Appendix B), "Template to help writing micro tasks".
// It does nothing but pass values, so the Appendix B aPlan runs end to end.
#include "registration.hpp"

namespace actionpool::utasks::detail {

namespace {

class Template final : public hal::UTask {
 public:
  hal::Step start(hal::UTaskContext& ctx) override {
    if (const proto::Value* v = input(ctx, "varName2")) {
      auto i = v->as_int();
      if (!i) return hal::Step::fail("varName2 must be an Integer, got '" + v->as_string() + "'",
                                     proto::Severity::Recoverable);
      ctx.outputs["retName1"] = *i;
    }
    return hal::Step::done();
  }
  hal::Step step(hal::UTaskContext&) override { return hal::Step::done(); }
};

}  // namespace

void register_template(hal::UTaskRegistry& registry) {
  registry.add({"Template",
                "",
                "template to help writing uTasks: returns retName1 = varName2",
                {{"varName1", proto::ValueType::String, false, "pseudo variable 1"},
                 {"varName2", proto::ValueType::Integer, false, "pseudo variable 2"},
                 {"varName3", proto::ValueType::Double, false, "pseudo variable 3"}},
                {{"retName1", proto::ValueType::Integer, false, "varName2, passed through"}}},
               [] { return std::make_unique<Template>(); });
}

}  // namespace actionpool::utasks::detail
