#pragma once
// Bearer-token check: with a token configured, writes (POST, PATCH, DELETE) need
// "Authorization: Bearer <token>", reads too with --auth-reads. Compared in constant time.
#include <optional>
#include <string>

#include "server/http_message.hpp"
#include "server/server_config.hpp"

namespace eelab::server {

bool constant_time_equal(const std::string& a, const std::string& b);
// A 401 response when the request is not authorised, nothing otherwise.
std::optional<HttpResponse> check_auth(const ServerConfig& config, const HttpRequest& request);

}  // namespace eelab::server
