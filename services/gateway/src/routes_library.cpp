// The task library: the robot's Task, Action, EL and workTask files (read from the folders its
// config names, like every service of the robot), and validation of posted XML with the same
// file:line diagnostics as `actionpool validate`. Names are looked up only inside the library:
// absolute paths, "..", NUL and symlinks that lead out are refused before anything is opened.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "actionpool/diagram/task_diagram.hpp"
#include "actionpool/proto/xml.hpp"
#include "gateway_impl.hpp"

namespace actionpool::gateway {

namespace {

constexpr std::size_t kMaxLibraryFile = std::size_t{4} << 20;

const std::vector<std::filesystem::path>* dirs_of(const proto::Library& lib, const std::string& kind) {
  if (kind == "tasks") return &lib.task_dirs;
  if (kind == "actions") return &lib.action_dirs;
  if (kind == "els") return &lib.el_dirs;
  if (kind == "worktasks") return &lib.worktask_dirs;
  return nullptr;
}

std::vector<std::string> list_dir(const std::vector<std::filesystem::path>& dirs) {
  std::vector<std::string> out;
  for (const auto& d : dirs) {
    std::error_code ec;
    for (std::filesystem::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      if (it->path().extension() != ".xml" || !it->is_regular_file(ec)) continue;
      out.push_back(it->path().filename().string());
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The file inside the library, or a problem: refused name (400), missing (404), leads out (400).
std::optional<std::filesystem::path> library_file(httplib::Response& res, const proto::Library& lib,
                                                  const std::vector<std::filesystem::path>& dirs, std::string name) {
  if (auto why = proto::Library::refusal(name)) {
    problem(res, proto::make_error(proto::ErrorCode::InvalidArgument, "library name '" + name + "': " + *why, "gateway"));
    return std::nullopt;
  }
  if (name.size() < 4 || name.compare(name.size() - 4, 4, ".xml") != 0) name += ".xml";
  auto found = lib.find(dirs, name);
  if (!found) {
    problem(res, proto::make_error(proto::ErrorCode::NotFound, "no library file '" + name + "'", "gateway"));
    return std::nullopt;
  }
  // A symlink inside a library folder must not lead out of it.
  std::error_code ec;
  const auto real = std::filesystem::canonical(*found, ec);
  bool inside = false;
  for (const auto& d : dirs) {
    const auto root = std::filesystem::canonical(d, ec);
    if (ec) continue;
    auto rel = real.lexically_relative(root);
    if (!rel.empty() && *rel.begin() != "..") inside = true;
  }
  if (!inside || !std::filesystem::is_regular_file(real, ec)) {
    problem(res, proto::make_error(proto::ErrorCode::InvalidArgument,
                                   "library file '" + name + "' leads out of the library or is not a regular file", "gateway"));
    return std::nullopt;
  }
  return real;
}

Json diagnostics_json(const proto::Diagnostics& d) {
  Json out = Json::array();
  for (const auto& item : d.items)
    out.push_back({{"file", item.file},
                   {"line", item.line},
                   {"severity", item.severity == proto::Diagnostic::Severity::Error ? "error" : "warning"},
                   {"message", item.message},
                   {"text", item.str()}});
  return out;
}

}  // namespace

void Gateway::Impl::install_library_routes() {
  on("GET", "/api/v1/library", false, [this](const httplib::Request&, httplib::Response& res, const auto&) {
    const auto& lib = options.robot.library;
    reply_json(res, 200, {{"tasks", list_dir(lib.task_dirs)},
                          {"actions", list_dir(lib.action_dirs)},
                          {"els", list_dir(lib.el_dirs)},
                          {"worktasks", list_dir(lib.worktask_dirs)}});
  });
  on("GET", "/api/v1/library/{kind}/{name}", false, [this](const httplib::Request&, httplib::Response& res, const auto& p) {
    const auto* dirs = dirs_of(options.robot.library, p[0]);
    if (!dirs)
      return problem(res, proto::make_error(proto::ErrorCode::NotFound,
                                            "no library folder '" + p[0] + "' (tasks, actions, els or worktasks)", "gateway"));
    auto file = library_file(res, options.robot.library, *dirs, p[1]);
    if (!file) return;
    std::error_code ec;
    if (std::filesystem::file_size(*file, ec) > kMaxLibraryFile || ec)
      return problem(res, proto::make_error(proto::ErrorCode::TooLarge, "library file is larger than 4 MiB", "gateway"));
    std::ifstream in(*file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    res.status = 200;
    res.set_content(text.str(), "application/xml");
  });
  on("GET", "/api/v1/library/tasks/{name}/diagram.svg", false, [this](const httplib::Request& req, httplib::Response& res, const auto& p) {
    auto file = library_file(res, options.robot.library, options.robot.library.task_dirs, p[0]);
    if (!file) return;
    auto task = proto::load_task(*file);
    if (!task) {
      Json extra = {{"code", "bad_request"}, {"diagnostics", diagnostics_json(task.diagnostics)}};
      return problem(res, 422, "bad_request", "Unprocessable Content", "the Task file does not load: " + task.diagnostics.str(), extra);
    }
    proto::Diagnostics diagnostics;
    proto::resolve(*task.value, options.robot.library, diagnostics);
    diagram::DiagramOptions o;
    o.pool = req.has_param("pool") ? req.get_param_value("pool")
                                   : (options.robot.resources.empty() ? std::string("base") : options.robot.resources.front().name);
    res.status = 200;
    res.set_content(diagram::task_svg(*task.value, o), "image/svg+xml");
  });
  on("POST", "/api/v1/library/validate", false, [this](const httplib::Request& req, httplib::Response& res, const auto&) {
    std::string xml = req.body, label = "posted.xml";
    if (req.get_header_value("Content-Type").find("json") != std::string::npos) {
      auto body = json_body(req);
      if (!body.ok()) return problem(res, body.error());
      if (!body.value().contains("xml") || !body.value()["xml"].is_string())
        return problem(res, proto::make_error(proto::ErrorCode::InvalidArgument, "the body needs \"xml\" (the file's text)", "gateway"));
      xml = body.value()["xml"].get<std::string>();
      if (body.value().contains("name") && body.value()["name"].is_string()) label = body.value()["name"].get<std::string>();
    }
    auto loaded = proto::parse_document(xml, label);
    proto::Diagnostics diagnostics = std::move(loaded.diagnostics);
    if (loaded) {
      std::visit(
          [&](auto& doc) {
            using T = std::decay_t<decltype(doc)>;
            if constexpr (std::is_same_v<T, proto::Plan>) proto::check_worktasks(doc, label, options.robot.library, diagnostics);
            else proto::resolve(doc, options.robot.library, diagnostics);
          },
          *loaded.value);
    }
    const bool valid = loaded && !diagnostics.has_errors();
    reply_json(res, 200, {{"valid", valid}, {"diagnostics", diagnostics_json(diagnostics)}});
  });
}

}  // namespace actionpool::gateway
