#pragma once
// The roadmap (thesis Fig. 6.9): nodes placed in free space and undirected edges between nodes
// that see each other; drawn once by hand for a building, used by the path planner (Algorithm 2).
#include <string>
#include <utility>
#include <vector>

#include "actionpool/rtl/vec2.hpp"

namespace actionpool::rtl {

struct Roadmap {
  struct Node {
    int id = 0;          // as written in the map file
    Vec2 p;
    std::string name;    // optional
  };
  std::vector<Node> nodes;
  std::vector<std::pair<int, int>> edges;  // indices into nodes (not ids)

  int index_of(int id) const;  // -1 if no node has that id
};

}  // namespace actionpool::rtl
