#include "server/meta_handlers.hpp"

#include "api/openapi_document.hpp"
#include "api/presets.hpp"
#include "api/robot_registry.hpp"
#include "api/version.hpp"

namespace eelab::server {

void add_meta_routes(Router& router, std::function<HealthInfo()> health) {
  router.add(
      "GET", "/api/v1/health",
      [health](HttpRequest&) {
        const HealthInfo h = health();
        return json_response(200,
                             {{"status", "ok"}, {"queued", h.queued}, {"running", h.running}, {"workers", h.workers}});
      },
      Router::Where::io_thread);
  router.add(
      "GET", "/api/v1/version", [](HttpRequest&) { return json_response(200, api::version_json()); },
      Router::Where::io_thread);
  router.add("GET", "/api/v1/presets", [](HttpRequest&) {
    static const nlohmann::json presets = api::presets();
    auto r = json_response(200, presets);
    r.set_header("Cache-Control", "public, max-age=300");
    return r;
  });
  router.add("GET", "/api/v1/robots", [](HttpRequest&) {
    static const nlohmann::json robots = api::robots_json();
    auto r = json_response(200, robots);
    r.set_header("Cache-Control", "public, max-age=300");
    return r;
  });
  router.add("GET", "/api/v1/openapi.json", [](HttpRequest&) {
    static const std::string body = api::openapi_json().dump();
    HttpResponse r;
    r.body = body;
    r.set_header("Cache-Control", "public, max-age=300");
    return r;
  });
}

}  // namespace eelab::server
