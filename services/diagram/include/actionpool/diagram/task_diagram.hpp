#pragma once
// The graphical representation of a Task (thesis §5.6.2, Figures 5.6 and 5.7), drawn as SVG from
// its XML: a lane per Action pool with its name on top and one lane, drawn differently, for the
// ELs; the graph flows down from the initial state (a solid circle in the Task's own lane);
// walls divide the sets; an Action is a block in three parts (the EL interaction before the
// aPlan, its name, the EL interaction after); alternatives (entries of one order number) stand
// side by side; ELs are rounded blocks in their lane, added with solid arrows and removed with
// dashed ones; the final state is an open circle with a solid one inside. One function, used by
// `actionpool diagram` and the gateway.
#include <string>

#include "actionpool/proto/model.hpp"

namespace actionpool::diagram {

struct DiagramOptions {
  std::string pool = "base";  // the pool the Task is assigned to (its initial state's lane)
  std::string title;          // default: the Task's name
};

// `task` as loaded and resolved (proto::load_task + proto::resolve): an entry whose Action could
// not be resolved is drawn with its file name and marked unresolved.
std::string task_svg(const proto::Task& task, const DiagramOptions& options = {});

// Text made safe for SVG/XML: the five special characters escaped, characters XML 1.0 forbids
// dropped, and at most `max` characters kept (with an ellipsis).
std::string xml_text(const std::string& text, std::size_t max = 60);

}  // namespace actionpool::diagram
