#pragma once
// GET /api/v1/health, /version, /presets, /openapi.json.
#include <functional>

#include "server/router.hpp"

namespace eelab::server {

struct HealthInfo {
  std::size_t queued = 0, running = 0;
  int workers = 0;
};

void add_meta_routes(Router& router, std::function<HealthInfo()> health);

}  // namespace eelab::server
