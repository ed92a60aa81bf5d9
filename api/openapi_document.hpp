#pragma once
// The published contract: api/openapi.yaml (OpenAPI 3.1), embedded at build time and served
// as JSON at /api/v1/openapi.json.
#include <nlohmann/json.hpp>
#include <string_view>

namespace eelab::api {
std::string_view openapi_yaml();
// The YAML converted to JSON (plain scalars typed as YAML 1.2 core schema: null, bool, int, float).
const nlohmann::json& openapi_json();
}  // namespace eelab::api
