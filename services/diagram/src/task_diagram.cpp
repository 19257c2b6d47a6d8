#include "actionpool/diagram/task_diagram.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace actionpool::diagram {

namespace {

constexpr double kLaneW = 230, kElLaneW = 200, kHeader = 46, kTop = 30;
constexpr double kBlockH = 78, kRowGap = 26, kWallGap = 22, kPad = 12;

struct Placed {
  const proto::TaskEntry* entry;
  double x, y, w;  // the block's box (height kBlockH)
};

std::string num(double v) {
  std::ostringstream o;
  o.precision(1);
  o << std::fixed << v;
  return o.str();
}

std::string el_label(const proto::ElInteraction& el) {
  std::string s = (el.kind == proto::ElInteraction::Kind::Add ? "+EL " : "−EL ") + std::to_string(el.el_id);
  if (el.header && !el.header->exe_filename.empty()) s += " " + el.header->exe_filename;
  else if (!el.filename.empty()) s += " " + el.filename;
  return s;
}

std::string pool_of(const proto::TaskEntry& e, const std::string& task_pool) {
  if (e.pool) return *e.pool;
  if (e.action && e.action->pool) return *e.action->pool;
  return task_pool;
}

}  // namespace

std::string xml_text(const std::string& text, std::size_t max) {
  std::string out;
  std::size_t chars = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') continue;  // forbidden in XML 1.0
    if ((c & 0xC0) != 0x80 && ++chars > max) {
      out += "…";
      break;
    }
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += static_cast<char>(c);
    }
  }
  return out;
}

std::string task_svg(const proto::Task& task, const DiagramOptions& options) {
  // Lanes: the Task's pool first, then every other pool in the order its Actions appear, then ELs.
  std::vector<std::string> lanes{options.pool};
  for (const auto& e : task.entries) {
    if (e.filename.empty()) continue;
    const std::string p = pool_of(e, options.pool);
    if (std::find(lanes.begin(), lanes.end(), p) == lanes.end()) lanes.push_back(p);
  }
  auto lane_x = [&](const std::string& pool) {
    const auto it = std::find(lanes.begin(), lanes.end(), pool);
    return static_cast<double>(it - lanes.begin()) * kLaneW;
  };
  const double el_x = static_cast<double>(lanes.size()) * kLaneW;
  const double width = el_x + kElLaneW;

  // Sets: the entries between walls (a wall entry may itself carry last="1").
  std::vector<std::vector<const proto::TaskEntry*>> sets(1);
  bool ends = false;
  for (const auto& e : task.entries) {
    if (!e.filename.empty()) sets.back().push_back(&e);
    if (e.wall || e.last) sets.emplace_back();
    if (e.last) {
      ends = true;
      break;
    }
  }
  while (!sets.empty() && sets.back().empty()) sets.pop_back();

  std::ostringstream body;
  double y = kHeader + kTop;
  const double start_cx = kLaneW / 2;
  body << "<circle class=\"initial\" cx=\"" << num(start_cx) << "\" cy=\"" << num(y) << "\" r=\"9\"/>\n";
  double last_y = y + 9;
  y += 30;

  struct ElMark {
    double y;
    bool add;
    double from_x;
    std::string label;
  };
  std::vector<ElMark> marks;
  std::map<int, double> el_block_y;  // EL id → where its block is drawn
  std::map<int, std::string> el_name;

  for (std::size_t s = 0; s < sets.size(); ++s) {
    // Within a set: per lane, one row per order number; alternatives (same order) side by side.
    std::map<std::string, std::map<int, std::vector<const proto::TaskEntry*>>> by_lane;
    for (const auto* e : sets[s]) by_lane[pool_of(*e, options.pool)][e->order].push_back(e);
    double set_bottom = y;
    for (const auto& [pool, groups] : by_lane) {
      double ly = y;
      for (const auto& [order, alts] : groups) {
        const double inner = kLaneW - 2 * kPad;
        const double w = (inner - (static_cast<double>(alts.size()) - 1) * 8) / static_cast<double>(alts.size());
        if (alts.size() > 1)
          body << "<rect class=\"alternatives\" x=\"" << num(lane_x(pool) + kPad - 5) << "\" y=\"" << num(ly - 5) << "\" width=\""
               << num(inner + 10) << "\" height=\"" << num(kBlockH + 10) << "\" rx=\"6\"/>\n"
               << "<text class=\"or\" x=\"" << num(lane_x(pool) + kPad - 3) << "\" y=\"" << num(ly - 8) << "\">OR</text>\n";
        for (std::size_t i = 0; i < alts.size(); ++i) {
          const proto::TaskEntry& e = *alts[i];
          const double x = lane_x(pool) + kPad + static_cast<double>(i) * (w + 8);
          const bool resolved = e.action.has_value();
          const std::string name = resolved && !e.action->name.empty() ? e.action->name : e.filename;
          std::string before, after;
          if (resolved) {
            for (const auto& el : e.action->el_start) before += (before.empty() ? "" : ", ") + el_label(el);
            for (const auto& el : e.action->el_final) after += (after.empty() ? "" : ", ") + el_label(el);
          }
          body << "<g class=\"action" << (resolved ? "" : " unresolved") << "\"><title>" << xml_text(e.filename, 200)
               << (resolved ? "" : " (not found in the library)") << "</title>\n"
               << "<rect class=\"block\" x=\"" << num(x) << "\" y=\"" << num(ly) << "\" width=\"" << num(w)
               << "\" height=\"" << num(kBlockH) << "\"/>\n"
               << "<rect class=\"elstart\" x=\"" << num(x + 4) << "\" y=\"" << num(ly + 4) << "\" width=\"" << num(w - 8)
               << "\" height=\"18\" rx=\"9\"/>\n"
               << "<text class=\"el\" x=\"" << num(x + w / 2) << "\" y=\"" << num(ly + 17) << "\">"
               << xml_text(before.empty() ? "ELstart: —" : before, static_cast<std::size_t>(w / 6)) << "</text>\n"
               << "<text class=\"name\" x=\"" << num(x + w / 2) << "\" y=\"" << num(ly + 44) << "\">"
               << xml_text(name, static_cast<std::size_t>(w / 7.5)) << "</text>\n"
               << "<rect class=\"elfinal\" x=\"" << num(x + 4) << "\" y=\"" << num(ly + kBlockH - 22) << "\" width=\""
               << num(w - 8) << "\" height=\"18\" rx=\"9\"/>\n"
               << "<text class=\"el\" x=\"" << num(x + w / 2) << "\" y=\"" << num(ly + kBlockH - 9) << "\">"
               << xml_text(after.empty() ? "ELfinal: —" : after, static_cast<std::size_t>(w / 6)) << "</text>\n</g>\n";
          if (resolved) {
            for (const auto& el : e.action->el_start) {
              marks.push_back({ly + 13, el.kind == proto::ElInteraction::Kind::Add, x + w, el_label(el)});
              if (el.kind == proto::ElInteraction::Kind::Add && !el_block_y.count(el.el_id)) {
                el_block_y[el.el_id] = ly + 13;
                el_name[el.el_id] = el.header && !el.header->exe_filename.empty() ? el.header->exe_filename : el.filename;
              }
            }
            for (const auto& el : e.action->el_final) {
              marks.push_back({ly + kBlockH - 13, el.kind == proto::ElInteraction::Kind::Add, x + w, el_label(el)});
              if (el.kind == proto::ElInteraction::Kind::Add && !el_block_y.count(el.el_id)) {
                el_block_y[el.el_id] = ly + kBlockH - 13;
                el_name[el.el_id] = el.header && !el.header->exe_filename.empty() ? el.header->exe_filename : el.filename;
              }
            }
          }
        }
        ly += kBlockH + kRowGap;
      }
      set_bottom = std::max(set_bottom, ly - kRowGap);
    }
    y = set_bottom + kWallGap;
    if (s + 1 < sets.size() || ends) {
      body << "<line class=\"wall\" x1=\"4\" y1=\"" << num(y) << "\" x2=\"" << num(el_x - 4) << "\" y2=\"" << num(y) << "\"/>\n"
           << "<text class=\"walllabel\" x=\"" << num(el_x - 8) << "\" y=\"" << num(y - 4) << "\">wall</text>\n";
      y += kWallGap;
    }
    last_y = y;
  }

  // The ELs' lane: a block per EL where it is first added; arrows from the Actions' sides.
  for (const auto& [id, ey] : el_block_y)
    body << "<rect class=\"elblock\" x=\"" << num(el_x + 20) << "\" y=\"" << num(ey - 14) << "\" width=\"" << num(kElLaneW - 40)
         << "\" height=\"28\" rx=\"14\"/>\n<text class=\"name\" x=\"" << num(el_x + kElLaneW / 2) << "\" y=\"" << num(ey + 5)
         << "\">" << xml_text("EL " + std::to_string(id) + (el_name[id].empty() ? "" : " " + el_name[id]), 24) << "</text>\n";
  for (const auto& m : marks)
    body << "<line class=\"" << (m.add ? "add" : "remove") << "\" x1=\"" << num(m.from_x) << "\" y1=\"" << num(m.y) << "\" x2=\""
         << num(el_x + 20) << "\" y2=\"" << num(m.y) << "\" marker-end=\"url(#arrow)\"><title>" << xml_text(m.label, 80)
         << "</title></line>\n";

  // The final state.
  const double end_y = last_y + 14;
  if (ends)
    body << "<circle class=\"final-ring\" cx=\"" << num(start_cx) << "\" cy=\"" << num(end_y) << "\" r=\"11\"/>\n"
         << "<circle class=\"final\" cx=\"" << num(start_cx) << "\" cy=\"" << num(end_y) << "\" r=\"6\"/>\n";
  if (task.permanent)
    body << "<text class=\"note\" x=\"" << num(start_cx) << "\" y=\"" << num(end_y + 28) << "\">permanent: starts again</text>\n";
  const double height = end_y + 44;

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"task-diagram\" width=\"" << num(width) << "\" height=\""
      << num(height) << "\" viewBox=\"0 0 " << num(width) << " " << num(height) << "\" font-family=\"sans-serif\">\n"
      << "<title>" << xml_text(options.title.empty() ? task.name : options.title, 120) << "</title>\n"
      << "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" "
         "orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#333\"/></marker>\n"
      << "<style>.lane{fill:#f7f9fc;stroke:#9aa7b8}.ellane{fill:#fff8e1;stroke:#c9a227;stroke-dasharray:6 4}"
         ".lanename{font-size:14px;font-weight:bold;text-anchor:middle;fill:#223}"
         ".block{fill:#fff;stroke:#345;stroke-width:1.5}.elstart,.elfinal{fill:#e8f0fe;stroke:#6b8fd6}"
         ".el{font-size:10px;text-anchor:middle;fill:#234}.name{font-size:12px;text-anchor:middle;fill:#111}"
         ".unresolved .block{stroke:#c00;stroke-dasharray:4 3}.alternatives{fill:none;stroke:#888;stroke-dasharray:3 3}"
         ".or{font-size:10px;fill:#555}.wall{stroke:#222;stroke-width:5}.walllabel{font-size:10px;text-anchor:end;fill:#555}"
         ".initial,.final{fill:#111}.final-ring{fill:none;stroke:#111;stroke-width:2}"
         ".elblock{fill:#ffe9a8;stroke:#a07c00}.add{stroke:#333;stroke-width:1.3}"
         ".remove{stroke:#333;stroke-width:1.3;stroke-dasharray:5 4}.note{font-size:11px;text-anchor:middle;fill:#444}"
         "</style></defs>\n";
  for (std::size_t i = 0; i < lanes.size(); ++i)
    svg << "<rect class=\"lane\" x=\"" << num(static_cast<double>(i) * kLaneW) << "\" y=\"0\" width=\"" << num(kLaneW)
        << "\" height=\"" << num(height) << "\"/>\n<text class=\"lanename\" x=\""
        << num(static_cast<double>(i) * kLaneW + kLaneW / 2) << "\" y=\"26\">" << xml_text("AP " + lanes[i], 28) << "</text>\n";
  svg << "<rect class=\"ellane\" x=\"" << num(el_x) << "\" y=\"0\" width=\"" << num(kElLaneW) << "\" height=\"" << num(height)
      << "\"/>\n<text class=\"lanename\" x=\"" << num(el_x + kElLaneW / 2) << "\" y=\"26\">EL</text>\n"
      << body.str() << "</svg>\n";
  return svg.str();
}

}  // namespace actionpool::diagram
