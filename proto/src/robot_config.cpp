#include "actionpool/proto/robot_config.hpp"

#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace actionpool::proto {

std::optional<std::string> DriverConfig::get(std::string_view key) const {
  auto it = params.find(std::string(key));
  if (it == params.end()) return std::nullopt;
  return it->second;
}

const ResourceConfig* RobotConfig::resource(std::string_view n) const {
  for (const auto& r : resources) {
    if (r.name == n) return &r;
    for (const auto& a : r.aliases)
      if (a == n) return &r;
  }
  return nullptr;
}

std::filesystem::path RobotConfig::resolve(const std::string& p) const {
  std::filesystem::path path(p);
  if (path.is_absolute() || folder.empty()) return path;
  return (folder / path).lexically_normal();
}

namespace {
std::vector<std::string> split_list(std::string_view s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',' || c == ' ') {
      if (!cur.empty()) out.push_back(cur), cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}
}  // namespace

Loaded<RobotConfig> parse_robot_config(std::string_view xml, const std::string& label,
                                       const std::filesystem::path& folder) {
  Loaded<RobotConfig> out;
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 0; i < xml.size(); ++i)
    if (xml[i] == '\n') starts.push_back(i + 1);
  auto line = [&](std::ptrdiff_t off) {
    if (off < 0) return 0;
    return static_cast<int>(std::upper_bound(starts.begin(), starts.end(), static_cast<std::size_t>(off)) - starts.begin());
  };
  auto& d = out.diagnostics;
  pugi::xml_document doc;
  auto res = doc.load_buffer(xml.data(), xml.size());
  if (!res) {
    d.error(label, line(res.offset), std::string("malformed XML: ") + res.description());
    return out;
  }
  auto root = doc.document_element();
  if (std::string_view(root.name()) != "Robot") {
    d.error(label, line(root.offset_debug()), std::string("root element must be <Robot>, got <") + root.name() + ">");
    return out;
  }
  auto known = [&](pugi::xml_node n, std::initializer_list<std::string_view> names) {
    for (auto a : n.attributes())
      if (std::find(names.begin(), names.end(), std::string_view(a.name())) == names.end())
        d.warn(label, line(n.offset_debug()), std::string("unknown attribute '") + a.name() + "' on <" + n.name() + ">");
  };
  RobotConfig c;
  c.folder = folder;
  known(root, {"name", "time_scale", "folder"});
  c.name = root.attribute("name").value();
  // A copy written elsewhere (the launcher's resolved config in its run directory) names the
  // original's folder, so its relative paths keep their meaning.
  if (auto a = root.attribute("folder")) c.folder = a.value();
  if (c.name.empty()) d.error(label, line(root.offset_debug()), "<Robot> needs a name");
  if (auto a = root.attribute("time_scale")) {
    std::string_view v = a.value();
    double ts = 0;
    auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), ts);
    if (ec != std::errc() || p != v.data() + v.size() || !(ts > 0) || !std::isfinite(ts))
      d.error(label, line(root.offset_debug()), "time_scale must be a positive number, got '" + std::string(v) + "'");
    else
      c.time_scale = ts;
  }
  bool have_driver = false;
  for (auto n : root.children()) {
    if (n.type() != pugi::node_element) continue;
    const std::string_view tag = n.name();
    const int ln = line(n.offset_debug());
    if (tag == "Resource") {
      known(n, {"name", "aliases", "endpoint", "events", "parent"});
      ResourceConfig r{n.attribute("name").value(), split_list(n.attribute("aliases").value()),
                       n.attribute("endpoint").value(), n.attribute("events").value(), n.attribute("parent").value()};
      if (r.name.empty()) d.error(label, ln, "<Resource> needs a name");
      else if (c.resource(r.name)) d.error(label, ln, "resource '" + r.name + "' is defined twice");
      if (r.endpoint.empty()) d.error(label, ln, "<Resource> '" + r.name + "' needs an endpoint");
      c.resources.push_back(r);
    } else if (tag == "Service") {
      known(n, {"name", "endpoint", "events"});
      const std::string s = n.attribute("name").value();
      if (s.empty() || !n.attribute("endpoint")) d.error(label, ln, "<Service> needs name and endpoint");
      else if (c.services.count(s)) d.error(label, ln, "service '" + s + "' is defined twice");
      else {
        c.services[s] = n.attribute("endpoint").value();
        if (n.attribute("events")) c.service_events[s] = n.attribute("events").value();
      }
    } else if (tag == "Driver") {
      known(n, {"name"});
      if (have_driver) d.error(label, ln, "only one <Driver> is allowed");
      have_driver = true;
      c.driver.name = n.attribute("name") ? n.attribute("name").value() : "sim";
      for (auto p : n.children()) {
        if (p.type() != pugi::node_element) continue;
        if (std::string_view(p.name()) != "Param") {
          d.warn(label, line(p.offset_debug()), std::string("unknown element <") + p.name() + "> in <Driver>");
          continue;
        }
        known(p, {"name", "value"});
        const std::string k = p.attribute("name").value();
        if (k.empty() || !p.attribute("value")) d.error(label, line(p.offset_debug()), "<Param> needs name and value");
        else if (c.driver.params.count(k)) d.error(label, line(p.offset_debug()), "driver parameter '" + k + "' is given twice");
        else c.driver.params[k] = p.attribute("value").value();
      }
    } else if (tag == "Library") {
      known(n, {"actions", "els", "tasks", "worktasks"});
      auto dirs = [&](const char* attr, std::vector<std::filesystem::path>& into) {
        for (const auto& s : split_list(n.attribute(attr).value())) into.push_back(c.resolve(s));
      };
      dirs("actions", c.library.action_dirs);
      dirs("els", c.library.el_dirs);
      dirs("tasks", c.library.task_dirs);
      dirs("worktasks", c.library.worktask_dirs);
    } else {
      d.warn(label, ln, "unknown element <" + std::string(tag) + "> in <Robot>");
    }
  }
  if (c.resources.empty()) d.error(label, line(root.offset_debug()), "<Robot> needs at least one <Resource>");
  if (!d.has_errors()) out.value = std::move(c);
  return out;
}

Loaded<RobotConfig> load_robot_config(const std::filesystem::path& file) {
  Diagnostics read;
  const auto text = read_input_file(file, kMaxRobotConfigBytes, read);
  if (!text) {
    Loaded<RobotConfig> out;
    out.diagnostics = std::move(read);
    return out;
  }
  auto out = parse_robot_config(*text, file.string(), file.parent_path());
  if (out.value) out.value->file = file;
  return out;
}

}  // namespace actionpool::proto
