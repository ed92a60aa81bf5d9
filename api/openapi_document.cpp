#include "api/openapi_document.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <regex>

namespace eelab::api {

std::string_view openapi_yaml_text();  // generated from api/openapi.yaml (openapi_yaml.cpp.in)

std::string_view openapi_yaml() { return openapi_yaml_text(); }

namespace {

nlohmann::json scalar(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return s;  // quoted: always a string
  if (s == "null" || s == "~" || s.empty()) return nullptr;
  if (s == "true") return true;
  if (s == "false") return false;
  static const std::regex integer(R"([-+]?[0-9]+)"), real(R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?)");
  if (std::regex_match(s, integer)) return std::stoll(s);
  if (std::regex_match(s, real)) return std::strtod(s.c_str(), nullptr);
  return s;
}

nlohmann::json to_json(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& kv : n) j[kv.first.Scalar()] = to_json(kv.second);
      return j;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& e : n) j.push_back(to_json(e));
      return j;
    }
    case YAML::NodeType::Scalar: return scalar(n);
    default: return nullptr;
  }
}

}  // namespace

const nlohmann::json& openapi_json() {
  static const nlohmann::json doc = to_json(YAML::Load(std::string(openapi_yaml_text())));
  return doc;
}

}  // namespace eelab::api
