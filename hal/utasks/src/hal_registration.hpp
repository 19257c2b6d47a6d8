#pragma once
// Registration of the HAL uTasks, one function per source file (see hal_utasks.cpp).
#include <vector>

#include "actionpool/hal/utask.hpp"

namespace actionpool::utasks::hal_detail {

void register_goto(hal::UTaskRegistry& registry);
void register_ptu_look_at(hal::UTaskRegistry& registry);
void register_take_image(hal::UTaskRegistry& registry);
void register_compute_wall_shots(hal::UTaskRegistry& registry);
void register_stitch_images(hal::UTaskRegistry& registry);
void register_store_texture(hal::UTaskRegistry& registry);
void register_track_human(hal::UTaskRegistry& registry);
void register_search_object(hal::UTaskRegistry& registry);
void register_say(hal::UTaskRegistry& registry);

// The pointing parameters PtuLookAt and TakeImage share (see ptu_target()).
std::vector<hal::UTaskParam> pointing_params();

}  // namespace actionpool::utasks::hal_detail
