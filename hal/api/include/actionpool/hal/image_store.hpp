#pragma once
// Images a robot's uTasks share by handle (thesis §7.2.2: the PTU's picture-taking Actions store
// images that the base's image-stitching Action reads). One store per Robot; thread-safe, since
// the base and the PTU pools may run on different loops. Images are immutable once stored.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/hal/sensors.hpp"

namespace actionpool::hal {

class ImageStore {
 public:
  // Store (or replace: a re-taken picture overwrites the spoiled one) the image under handle.
  void put(std::string handle, Image image);
  std::shared_ptr<const Image> get(std::string_view handle) const;  // nullptr if none
  bool erase(std::string_view handle);
  // Handles in name order; only those starting with prefix if one is given.
  std::vector<std::string> handles(std::string_view prefix = {}) const;
  // A handle not used yet: prefix followed by a running number ("image1", "image2", ...).
  std::string next_handle(std::string_view prefix = "image");
  std::size_t size() const;

 private:
  mutable std::mutex mu_;
  std::map<std::string, std::shared_ptr<const Image>, std::less<>> images_;
  std::uint64_t counter_ = 0;
};

}  // namespace actionpool::hal
