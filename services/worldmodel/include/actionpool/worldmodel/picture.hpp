#pragma once
// Object pictures (Table A.2 pic_front / pic_back): JPEG or PNG, recognised by their magic bytes,
// and at most kMaxPictureBytes (the database refuses bigger ones too).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "actionpool/worldmodel/error.hpp"

namespace actionpool::worldmodel {

inline constexpr std::size_t kMaxPictureBytes = 1 << 20;

enum class PictureFormat { Jpeg, Png };
enum class PictureSide { Front, Back };

std::optional<PictureFormat> detect_picture_format(std::span<const std::uint8_t> bytes);
std::string_view mime_type(PictureFormat format);
std::string_view file_extension(PictureFormat format);
std::string_view to_string(PictureSide side);

// nullopt if the bytes are a JPEG or PNG within the limit, else why not.
Status check_picture(std::span<const std::uint8_t> bytes, std::size_t max_bytes = kMaxPictureBytes);

struct Picture {
  PictureFormat format = PictureFormat::Jpeg;
  std::vector<std::uint8_t> bytes;
};

}  // namespace actionpool::worldmodel
