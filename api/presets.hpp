#pragma once
// The paper's set-ups as run requests, ready to run or POST (sect. 5.1-5.2; model-notes): each
// robot descriptor's preset (api/robot_registry.hpp).
#include <nlohmann/json.hpp>
#include <string>

namespace eelab::api {
nlohmann::json preset_snake();  // n = 10, lateral undulation, α = 30°, ω = 120°/s, δ = 40°, 4 m
nlohmann::json preset_rov();    // τx = 2000 N, ν(0) = [0 0 −2 0 0 0], 4 m rise
nlohmann::json presets();       // {"snake": ..., "rov": ...}: one per registered robot
const nlohmann::json* preset_named(const std::string& name);  // null when no robot has that name
std::string preset_list();                                    // the preset names, comma-separated: "snake, rov"
}  // namespace eelab::api
