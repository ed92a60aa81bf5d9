#include "api/problem.hpp"

namespace eelab::api {

nlohmann::json Problem::to_json() const {
  nlohmann::json j = {{"type", type}, {"title", title}, {"status", status}};
  if (!detail.empty()) j["detail"] = detail;
  if (!errors.empty()) {
    auto& arr = j["errors"] = nlohmann::json::array();
    for (const auto& e : errors) arr.push_back({{"field", e.field}, {"value", e.value}, {"limit", e.limit}});
  }
  return j;
}

Problem invalid_fields(std::vector<FieldError> errors) {
  Problem p;
  p.type = "/problems/invalid-fields";
  p.title = "Invalid run request";
  p.status = 422;
  std::string detail = std::to_string(errors.size()) + (errors.size() == 1 ? " field is" : " fields are") + " invalid:";
  for (const auto& e : errors) detail += " " + e.field + " (" + e.limit + ");";
  detail.pop_back();
  p.detail = detail;
  p.errors = std::move(errors);
  return p;
}

Problem malformed_json(const std::string& what) {
  Problem p;
  p.type = "/problems/malformed-json";
  p.title = "Malformed JSON";
  p.status = 400;
  p.detail = what;
  return p;
}

}  // namespace eelab::api
