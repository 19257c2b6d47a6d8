#pragma once
// X3D export of a world-model snapshot (thesis Figure 5.4): one Transform per object nested as
// the object tree, a shape per Table A.1, colour from the hue, existence as opacity, pictures as
// ImageTexture (data: URIs, or files next to the .x3d).
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "actionpool/worldmodel/change.hpp"
#include "actionpool/worldmodel/error.hpp"

namespace actionpool::worldmodel {

struct X3dOptions {
  enum class Textures { DataUri, Files, None };
  Textures textures = Textures::DataUri;
  std::string title = "ActionPool world model";
};

struct X3dDocument {
  std::string xml;
  // With Textures::Files: relative file name -> bytes, to be written beside the .x3d.
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> files;
};

X3dDocument to_x3d(const Snapshot& snapshot, const X3dOptions& options = {});

// Writes the document and, with Textures::Files, its pictures into the same folder.
Status write_x3d(const std::filesystem::path& path, const Snapshot& snapshot, const X3dOptions& options = {});

}  // namespace actionpool::worldmodel
