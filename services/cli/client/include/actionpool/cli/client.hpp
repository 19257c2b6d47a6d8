#pragma once
// The command-line client for people (services/cli/README.md): each subcommand finds the stack,
// sends its requests over runtime::SyncClient with the wire types, and prints a readable table
// or, with --json, the replies' JSON. Exit codes: 0 done, 1 refused (the service answered with an
// error), 2 usage or unreachable. When nothing answers it says so in one actionable line naming
// the endpoint: "no pool answered at ipc://… within 1 s — is `actionpool up` running?".
//
// Where the stack is: --endpoint URL (one node, every request goes there), else --robot FILE (a
// resolved or fully specified robot config), else the state file of the stack `actionpool up`
// started (--run-dir DIR, default launcher::default_run_dir()).
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "actionpool/cli/command.hpp"
#include "actionpool/launcher/resolve.hpp"
#include "actionpool/proto/result.hpp"
#include "actionpool/proto/wire/codec.hpp"
#include "actionpool/runtime/client.hpp"

namespace actionpool::cli {

inline constexpr int kExitRefused = 1;      // the service answered with an error
inline constexpr int kExitUnreachable = 2;  // nothing answered, or no stack was found

struct ClientOptions {
  std::optional<std::filesystem::path> robot;
  std::optional<std::string> endpoint;
  std::optional<std::filesystem::path> run_dir;
  bool json = false;
  double timeout = 1.0;  // wall seconds for a reply
};

// Takes the options every client subcommand shares (--robot, --endpoint, --run-dir, --json,
// --timeout) out of args and returns the rest; an error (bad_request) for a malformed one.
proto::Result<std::vector<std::string>> take_client_options(std::span<const std::string> args, ClientOptions& options);
// Usage text of those options, for the subcommands' usage.
extern const std::string_view kClientOptionsUsage;

// The readable name of a node for messages: "pool" for pool.*, "world model", ...
std::string describe_node(const std::string& node);

class Session {
 public:
  Session(ClientOptions options, std::ostream& out, std::ostream& err);
  ~Session();

  const ClientOptions& options() const { return options_; }
  std::ostream& out() { return out_; }
  std::ostream& err() { return err_; }

  // Finds the stack (once); an error says where it looked and what to do.
  proto::Status locate();
  // The resources (pool names) of the robot; with --endpoint only, {"base"} unless --pool names one.
  proto::Result<std::vector<std::string>> pools();
  // The request endpoint of a node.
  proto::Result<std::string> endpoint(const std::string& node);
  // Where the stack came from, for messages ("the stack in /run/user/0/actionpool").
  const std::string& where() const { return where_; }

  // One request to a node, bounded by the timeout, no retry (a person is waiting; a retried
  // mutation would be applied once anyway). A timeout becomes the actionable message.
  template <proto::wire::RequestMessage T>
  proto::Result<typename T::Reply> call(const std::string& node, const T& request) {
    auto c = client(node);
    if (!c.ok()) return c.error();
    auto r = c.value()->call(request, runtime::CallOptions{options_.timeout, 0, {}, {}});
    if (!r.ok()) return explain(node, r.error());
    return std::move(r.value());
  }

  // Prints the error (one line on err) and returns the exit code for it.
  int fail(const proto::Error& e);
  // Prints JSON (with --json) on out.
  void print_json(const proto::wire::Json& j);

 private:
  proto::Result<runtime::SyncClient*> client(const std::string& node);
  proto::Error explain(const std::string& node, const proto::Error& e);

  ClientOptions options_;
  std::ostream& out_;
  std::ostream& err_;
  bool located_ = false;
  std::map<std::string, launcher::Endpoints> nodes_;
  std::vector<std::string> pools_;
  std::string where_;
  std::map<std::string, std::unique_ptr<runtime::SyncClient>> clients_;
};

// A plain text table: columns padded to their widest cell, a header line.
class Table {
 public:
  explicit Table(std::vector<std::string> headers) : headers_(std::move(headers)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  bool empty() const { return rows_.empty(); }
  void print(std::ostream& out) const;

 private:
  std::vector<std::string> headers_;
  std::vector<std::vector<std::string>> rows_;
};

// Number formatting for tables: at most `digits` decimals, trailing zeros dropped.
std::string num(double v, int digits = 2);
// "k=v" -> a typed value (integer, number, else string); nullopt without '='.
std::optional<std::pair<std::string, proto::Value>> parse_param(const std::string& text);
// A non-negative integer id; nullopt if it is not one.
std::optional<proto::Id> parse_id(const std::string& text);
std::optional<double> parse_number(const std::string& text);

// Usage error: prints "actionpool <cmd>: <message>" and the usage, returns kExitUsage.
int usage_error(std::ostream& err, std::string_view command, const std::string& message, std::string_view usage);

}  // namespace actionpool::cli
