#pragma once
// Private to the gateway: the HTTP server's types and the helpers every route uses. httplib.h
// stays inside the gateway's .cpp files (its <resolv.h> breaks Eigen, STYLE.md).
#include <httplib.h>

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "actionpool/proto/error.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::gateway {

using Json = nlohmann::json;

// RFC 9457 problem details: `type` is a URI under /problems/<slug>, `status` the HTTP status,
// `detail` what a user can do about it; `code` the stable error code, `source` who refused.
void problem(httplib::Response& res, int status, std::string_view slug, const std::string& title,
             const std::string& detail, Json extra = Json::object());
void problem(httplib::Response& res, const proto::Error& error);
std::string status_title(int status);  // "Not Found" …
void reply_json(httplib::Response& res, int status, const Json& body);

// The request body as JSON, with the wire's nesting and size limits (a 100,000-deep body is a
// bad_request, not a stack overflow). An empty body is an empty object.
proto::Result<Json> json_body(const httplib::Request& req);


}  // namespace actionpool::gateway
