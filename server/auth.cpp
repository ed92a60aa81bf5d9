#include "server/auth.hpp"

namespace eelab::server {

bool constant_time_equal(const std::string& a, const std::string& b) {
  // Runs over the longer length whatever the inputs, so timing reveals neither content nor prefix.
  const std::size_t n = std::max(a.size(), b.size());
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= x ^ y;
  }
  return diff == 0;
}

std::optional<HttpResponse> check_auth(const ServerConfig& config, const HttpRequest& req) {
  if (config.auth_token.empty()) return std::nullopt;
  const bool write = req.method == "POST" || req.method == "PATCH" || req.method == "DELETE" || req.method == "PUT";
  const bool open_path =
      req.path == "/api/v1/health" || req.path == "/api/v1/version" || req.path == "/api/v1/openapi.json";
  if (!write && (!config.auth_reads || open_path)) return std::nullopt;
  const std::string h = req.header("authorization");
  // The scheme name is case-insensitive (RFC 9110 §11.1).
  std::string scheme = h.substr(0, 7);
  for (auto& c : scheme) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::string prefix = "Bearer ";
  if (h.size() > prefix.size() && scheme == "bearer " &&
      constant_time_equal(h.substr(prefix.size()), config.auth_token))
    return std::nullopt;
  auto r =
      problem_response(401, "Unauthorized",
                       h.empty() ? "this request needs Authorization: Bearer <token>" : "the bearer token is not valid",
                       "/problems/unauthorized");
  r.set_header("WWW-Authenticate", "Bearer realm=\"eelab\"");
  return r;
}

}  // namespace eelab::server
