#pragma once
// One point an optimization tried: the values set, the run's outcome, its objective and
// constraint values, and whether it is feasible.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace eelab::optimize {

struct Evaluation {
  std::size_t index = 0;  // order of evaluation, from 0 (one per simulation run)
  std::vector<double> x;  // the vary values (integer fields as integers), problem order
  std::string request_hash;
  std::string status;  // completed, time_limit, diverged, invalid, error
  std::string message;
  std::vector<std::optional<double>> objectives;   // each objective field's value (as in the result)
  std::vector<std::optional<double>> constraints;  // each constraint field's value
  double violation = 0;    // sum over constraints of the violation relative to the bound (0: all met)
  bool feasible = false;   // completed, every objective has a value and violation == 0
  nlohmann::json request;  // the normalized request (null when invalid)
  nlohmann::json result;   // the result document (null when the run did not finish)
};

// The evaluation as an output record: {index, x: {path: value}, status, objectives, ...}.
nlohmann::json evaluation_json(const Evaluation& e, const std::vector<std::string>& paths,
                               const std::vector<std::string>& objective_names, bool with_documents);

}  // namespace eelab::optimize
