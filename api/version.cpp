#include "api/version.hpp"

#include "eelab/version.hpp"

namespace eelab::api {
std::string version_string() { return std::string(EELAB_VERSION) + "+" + EELAB_GIT_COMMIT; }
nlohmann::json version_json() { return {{"release", EELAB_VERSION}, {"commit", EELAB_GIT_COMMIT}}; }
}  // namespace eelab::api
