#include "http.hpp"

#include "actionpool/proto/wire/envelope.hpp"

namespace actionpool::gateway {

namespace {
std::string title_of(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 409: return "Conflict";
    case 413: return "Content Too Large";
    case 415: return "Unsupported Media Type";
    case 422: return "Unprocessable Content";
    case 429: return "Too Many Requests";
    case 500: return "Internal Server Error";
    case 502: return "Bad Gateway";
    case 503: return "Service Unavailable";
    case 504: return "Gateway Timeout";
    default: return "Error";
  }
}
}  // namespace

std::string status_title(int status) { return title_of(status); }

void problem(httplib::Response& res, int status, std::string_view slug, const std::string& title,
             const std::string& detail, Json extra) {
  Json body = {{"type", "/problems/" + std::string(slug)}, {"title", title}, {"status", status}, {"detail", detail}};
  for (auto& [k, v] : extra.items()) body[k] = v;
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, Json::error_handler_t::replace), "application/problem+json");
}

void problem(httplib::Response& res, const proto::Error& error) {
  const int status = proto::http_status(error.code);
  const std::string code(proto::to_string(error.code));
  Json extra = {{"code", code}};
  if (!error.source.empty()) extra["source"] = error.source;
  problem(res, status, code, title_of(status), error.message, std::move(extra));
}

void reply_json(httplib::Response& res, int status, const Json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, Json::error_handler_t::replace), "application/json");
}

proto::Result<Json> json_body(const httplib::Request& req) {
  if (req.body.empty()) return Json::object();
  auto parsed = proto::wire::parse_json(req.body);
  if (!parsed.ok()) {
    proto::Error e = parsed.error();
    e.message = "the request body is not valid JSON: " + e.message;
    return e;
  }
  if (!parsed.value().is_object())
    return proto::make_error(proto::ErrorCode::InvalidArgument, "the request body must be a JSON object", "gateway");
  return parsed.value();
}

}  // namespace actionpool::gateway
