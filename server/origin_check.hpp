#pragma once
// Who may talk to the server from a browser (docs/reliability.md, "Who gets in"):
//   - DNS rebinding: a page on evil.example whose name is made to resolve to 127.0.0.1 sends
//     "Host: evil.example". check_host accepts only loopback names (localhost, 127.x.y.z, [::1]),
//     the bound address and --allowed-hosts; a server bound to a wildcard address (0.0.0.0, ::)
//     checks Host only when --allowed-hosts is given. Refused: 403.
//   - Cross-site requests: a page elsewhere can POST "simple" requests (no preflight) to the
//     server. check_origin refuses state-changing requests (POST, PUT, PATCH, DELETE) and
//     WebSocket upgrades whose Origin is neither the server's own (the Host it was sent to) nor
//     in --allowed-origins. Requests without Origin (curl, scripts) pass.
#include <optional>

#include "server/http_message.hpp"
#include "server/server_config.hpp"

namespace eelab::server {

std::optional<HttpResponse> check_host(const ServerConfig& config, const HttpRequest& request);
std::optional<HttpResponse> check_origin(const ServerConfig& config, const HttpRequest& request, bool upgrade);

}  // namespace eelab::server
