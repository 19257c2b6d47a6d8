#pragma once
// Binary frames beside a message's JSON (images, laser ranges, pictures): raw bytes, never base64.
#include <cstdint>
#include <vector>

namespace actionpool::runtime {

using Frame = std::vector<std::uint8_t>;
using Frames = std::vector<Frame>;

}  // namespace actionpool::runtime
