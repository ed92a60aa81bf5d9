#pragma once
// The paper's set-ups as run requests, ready to run or POST (sect. 5.1-5.2; model-notes).
#include <nlohmann/json.hpp>

namespace eelab::api {
nlohmann::json preset_snake();  // n = 10, lateral undulation, α = 30°, ω = 120°/s, δ = 40°, 4 m
nlohmann::json preset_rov();    // τx = 2000 N, ν(0) = [0 0 −2 0 0 0], 4 m rise
nlohmann::json presets();       // {"snake": ..., "rov": ...}
}  // namespace eelab::api
