#include "actionpool/worldmodel/picture.hpp"

#include <algorithm>
#include <array>
#include <string>

namespace actionpool::worldmodel {

std::optional<PictureFormat> detect_picture_format(std::span<const std::uint8_t> b) {
  static constexpr std::array<std::uint8_t, 3> jpeg{0xFF, 0xD8, 0xFF};
  static constexpr std::array<std::uint8_t, 8> png{0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (b.size() >= png.size() && std::equal(png.begin(), png.end(), b.begin())) return PictureFormat::Png;
  if (b.size() >= jpeg.size() && std::equal(jpeg.begin(), jpeg.end(), b.begin())) return PictureFormat::Jpeg;
  return std::nullopt;
}

std::string_view mime_type(PictureFormat f) { return f == PictureFormat::Png ? "image/png" : "image/jpeg"; }
std::string_view file_extension(PictureFormat f) { return f == PictureFormat::Png ? "png" : "jpg"; }
std::string_view to_string(PictureSide s) { return s == PictureSide::Front ? "pic_front" : "pic_back"; }

Status check_picture(std::span<const std::uint8_t> bytes, std::size_t max_bytes) {
  if (bytes.empty()) return make_error(ErrorCode::InvalidArgument, "picture is empty");
  if (bytes.size() > max_bytes)
    return make_error(ErrorCode::InvalidArgument, "picture has " + std::to_string(bytes.size()) + " bytes, more than the limit of " +
                                                      std::to_string(max_bytes));
  if (!detect_picture_format(bytes))
    return make_error(ErrorCode::InvalidArgument, "picture is neither JPEG nor PNG (unknown magic bytes)");
  return {};
}

}  // namespace actionpool::worldmodel
