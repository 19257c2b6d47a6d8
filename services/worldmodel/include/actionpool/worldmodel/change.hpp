#pragma once
// Change events of the world model: every committed change of an object has the next sequence
// number (gap-free, in commit order), so later services can publish `wm.object.updated` with
// sequence numbers and serve a snapshot to late joiners (the zguide's Clone pattern, SPEC §4).
#include <cstdint>
#include <map>
#include <string_view>
#include <vector>

#include "actionpool/worldmodel/object.hpp"
#include "actionpool/worldmodel/picture.hpp"

namespace actionpool::worldmodel {

enum class ChangeKind { Created, Updated, Deleted };
std::string_view to_string(ChangeKind kind);

struct Change {
  std::int64_t seq = 0;
  Id object = 0;
  ChangeKind kind = ChangeKind::Updated;
  std::int64_t version = 0;  // the object's version after the change
};

struct ObjectPictures {
  std::optional<Picture> front, back;
};

// Every object as of change `seq` (one consistent read).
struct Snapshot {
  std::int64_t seq = 0;
  std::vector<Object> objects;
  std::map<Id, ObjectPictures> pictures;  // filled only when asked for
};

}  // namespace actionpool::worldmodel
