#include "api/field_path.hpp"

#include <set>
#include <stdexcept>

#include "api/json_text.hpp"
#include "api/robot_registry.hpp"
#include "api/run_request_json.hpp"

namespace eelab::api {

namespace {
// The request's top-level names: the common sections and every robot's (api/robot_registry.hpp).
const std::set<std::string>& sections() {
  static const std::set<std::string> all = [] {
    std::set<std::string> s = {"robot", "stop", "solver", "output", "mission"};
    for (const RobotDescriptor* d : robots()) s.insert(d->sections.begin(), d->sections.end());
    return s;
  }();
  return all;
}
}  // namespace

nlohmann::json::json_pointer field_pointer(const std::string& path) {
  if (path.empty()) throw std::invalid_argument("empty field path");
  std::string ptr;
  std::size_t i = 0;
  bool first = true;
  while (i < path.size()) {
    std::size_t j = path.find_first_of(".[", i);
    const std::string name = path.substr(i, j == std::string::npos ? std::string::npos : j - i);
    if (name.empty()) throw std::invalid_argument("malformed field path \"" + path + "\"");
    // Field names are identifiers: no '~' or '/', which would be JSON-pointer syntax.
    if (name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != std::string::npos)
      throw std::invalid_argument("field names are letters, digits and _ in \"" + path + "\"");
    // A bare name is a field of the default robot's first section: "links" → snake.links.
    if (first && !sections().count(name)) ptr += "/" + robots().front()->sections.front();
    first = false;
    ptr += "/" + name;
    i = j == std::string::npos ? path.size() : j;
    while (i < path.size() && path[i] == '[') {
      const std::size_t k = path.find(']', i);
      if (k == std::string::npos || k == i + 1) throw std::invalid_argument("malformed index in \"" + path + "\"");
      const std::string idx = path.substr(i + 1, k - i - 1);
      if (idx.find_first_not_of("0123456789") != std::string::npos)
        throw std::invalid_argument("index must be a non-negative integer in \"" + path + "\"");
      // No array of a request is longer than a snake's joints (links - 1 <= 199): an index past
      // the bound is refused here, before any array is grown to reach it.
      if (idx.size() > 4 || std::stoul(idx) > kMaxFieldIndex)
        throw std::invalid_argument("index " + idx + " is over the limit of " + std::to_string(kMaxFieldIndex) +
                                    " in \"" + path + "\"");
      ptr += "/" + idx;
      i = k + 1;
    }
    if (i < path.size()) {
      if (path[i] != '.') throw std::invalid_argument("malformed field path \"" + path + "\"");
      ++i;
      if (i == path.size()) throw std::invalid_argument("malformed field path \"" + path + "\"");
    }
  }
  return nlohmann::json::json_pointer(ptr);
}

void set_field(nlohmann::json& request, const std::string& path, const nlohmann::json& value,
               const nlohmann::json& defaults) {
  const auto ptr = field_pointer(path);
  // Walk the pointer; before an array index, make sure the array exists (from the defaults).
  nlohmann::json::json_pointer prefix;
  const std::string text = ptr.to_string();
  std::size_t i = 1;
  while (i < text.size()) {
    const std::size_t j = text.find('/', i);
    const std::string token = text.substr(i, j == std::string::npos ? std::string::npos : j - i);
    const bool index = token.find_first_not_of("0123456789") == std::string::npos;
    if (index && !request.contains(prefix) && defaults.contains(prefix)) request[prefix] = defaults[prefix];
    prefix /= token;
    if (j == std::string::npos) break;
    i = j + 1;
  }
  request[ptr] = value;
}

nlohmann::json default_request_for(const nlohmann::json& request) {
  const RobotDescriptor* robot = nullptr;
  if (request.is_object() && request.contains("robot") && request["robot"].is_string())
    robot = find_robot(request["robot"].get<std::string>());
  if (!robot) robot = robots().front();
  return normalized_request(parse_run_request(nlohmann::json{{"robot", robot->name()}}));
}

nlohmann::json parse_value(const std::string& text) {
  JsonText t = parse_json_text(text);
  return t.ok() ? std::move(t.value) : nlohmann::json(text);
}

}  // namespace eelab::api
