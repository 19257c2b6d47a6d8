#include "actionpool/utasks/basic_utasks.hpp"

#include "registration.hpp"

namespace actionpool::utasks {

namespace detail {
const proto::Value* input(const hal::UTaskContext& ctx, std::string_view name) {
  auto it = ctx.inputs.find(name);
  if (it == ctx.inputs.end() || it->second.is_unknown()) return nullptr;
  return &it->second;
}
}  // namespace detail

void register_basic_utasks(hal::UTaskRegistry& registry) {
  detail::register_sleep(registry);
  detail::register_template(registry);
  detail::register_flow(registry);
}

}  // namespace actionpool::utasks
