#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace eelab::api {
std::string version_string();   // "0.1.0+<commit>"
nlohmann::json version_json();  // {"release": ..., "commit": ...}
}  // namespace eelab::api
