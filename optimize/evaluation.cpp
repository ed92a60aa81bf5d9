#include "optimize/evaluation.hpp"

namespace eelab::optimize {

using nlohmann::json;

json evaluation_json(const Evaluation& e, const std::vector<std::string>& paths,
                     const std::vector<std::string>& objective_names, bool with_documents) {
  json x = json::object();
  for (std::size_t i = 0; i < paths.size() && i < e.x.size(); ++i) x[paths[i]] = e.x[i];
  json objectives = json::object();
  for (std::size_t i = 0; i < objective_names.size() && i < e.objectives.size(); ++i)
    objectives[objective_names[i]] = e.objectives[i] ? json(*e.objectives[i]) : json(nullptr);
  json j = {{"index", e.index},
            {"x", x},
            {"status", e.status},
            {"objectives", objectives},
            {"feasible", e.feasible},
            {"constraint_violation", e.violation},
            {"request_hash", e.request_hash}};
  if (!e.message.empty()) j["message"] = e.message;
  if (with_documents) {
    j["request"] = e.request;
    j["result"] = e.result;
  }
  return j;
}

}  // namespace eelab::optimize
