#pragma once
// Registration of the basic uTasks, one function per source file.
#include <memory>
#include <string_view>

#include "actionpool/hal/utask.hpp"

namespace actionpool::utasks::detail {

void register_sleep(hal::UTaskRegistry& registry);
void register_template(hal::UTaskRegistry& registry);
void register_flow(hal::UTaskRegistry& registry);

// The input `name`, if given and not Unknown.
const proto::Value* input(const hal::UTaskContext& ctx, std::string_view name);

}  // namespace actionpool::utasks::detail
