#include "actionpool/utasks/hal_utasks.hpp"

#include "hal_registration.hpp"

namespace actionpool::utasks {

void register_hal_utasks(hal::UTaskRegistry& registry) {
  hal_detail::register_goto(registry);
  hal_detail::register_ptu_look_at(registry);
  hal_detail::register_take_image(registry);
  hal_detail::register_compute_wall_shots(registry);
  hal_detail::register_stitch_images(registry);
  hal_detail::register_store_texture(registry);
  hal_detail::register_track_human(registry);
  hal_detail::register_search_object(registry);
  hal_detail::register_say(registry);
}

}  // namespace actionpool::utasks
