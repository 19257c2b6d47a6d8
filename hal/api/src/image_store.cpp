#include "actionpool/hal/image_store.hpp"

namespace actionpool::hal {

void ImageStore::put(std::string handle, Image image) {
  auto shared = std::make_shared<const Image>(std::move(image));
  std::lock_guard lock(mu_);
  images_[std::move(handle)] = std::move(shared);
}

std::shared_ptr<const Image> ImageStore::get(std::string_view handle) const {
  std::lock_guard lock(mu_);
  auto it = images_.find(handle);
  return it == images_.end() ? nullptr : it->second;
}

bool ImageStore::erase(std::string_view handle) {
  std::lock_guard lock(mu_);
  auto it = images_.find(handle);
  if (it == images_.end()) return false;
  images_.erase(it);
  return true;
}

std::vector<std::string> ImageStore::handles(std::string_view prefix) const {
  std::lock_guard lock(mu_);
  std::vector<std::string> out;
  for (auto it = images_.lower_bound(prefix); it != images_.end() && it->first.starts_with(prefix); ++it)
    out.push_back(it->first);
  return out;
}

std::string ImageStore::next_handle(std::string_view prefix) {
  std::lock_guard lock(mu_);
  for (;;) {
    std::string h = std::string(prefix) + std::to_string(++counter_);
    if (!images_.contains(h)) return h;
  }
}

std::size_t ImageStore::size() const {
  std::lock_guard lock(mu_);
  return images_.size();
}

}  // namespace actionpool::hal
