#pragma once
// RFC 9457 problem documents. Every client error names the field, the value given and the
// limit it broke; a request with several bad fields lists all of them.

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace eelab::api {

struct FieldError {
  std::string field;     // dotted path, e.g. "gait.alpha_deg" or "thrust.tau[2]"
  nlohmann::json value;  // the value given (null when missing)
  std::string limit;     // the rule it broke, e.g. "|alpha_deg| <= 180"
};

struct Problem {
  std::string type = "about:blank";
  std::string title;
  int status = 400;
  std::string detail;
  std::vector<FieldError> errors;

  nlohmann::json to_json() const;
};

Problem invalid_fields(std::vector<FieldError> errors);  // 422 with every bad field
Problem malformed_json(const std::string& what);         // 400

// Thrown by parsers; carries the complete problem.
class ProblemError : public std::runtime_error {
 public:
  explicit ProblemError(Problem p) : std::runtime_error(p.title), problem_(std::move(p)) {}
  const Problem& problem() const { return problem_; }

 private:
  Problem problem_;
};

}  // namespace eelab::api
