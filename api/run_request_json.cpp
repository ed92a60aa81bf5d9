#include "api/run_request_json.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "api/field_reader.hpp"

namespace eelab::api {

using nlohmann::json;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
const Range kNonNegative{0, 1e9};
const Range kPositive{0, 1e9, true};

std::vector<double> to_vec(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
template <int N>
Eigen::Matrix<double, N, 1> to_eigen(const std::vector<double>& v) {
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) out[i] = v[i];
  return out;
}
json matrix_json(const Matrix6d& m) {
  json rows = json::array();
  for (int i = 0; i < 6; ++i) {
    json row = json::array();
    for (int j = 0; j < 6; ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}
Matrix6d matrix_from(const std::vector<std::vector<double>>& m) {
  Matrix6d out;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) out(i, j) = m[i][j];
  return out;
}

GaitPattern pattern_from(const std::string& s) {
  if (s == "eel") return GaitPattern::eel;
  if (s == "custom") return GaitPattern::custom;
  return GaitPattern::lateral;
}
const char* pattern_name(GaitPattern p) {
  switch (p) {
    case GaitPattern::lateral: return "lateral";
    case GaitPattern::eel: return "eel";
    case GaitPattern::custom: return "custom";
  }
  return "lateral";
}
DistanceMetric metric_from(const std::string& s) {
  if (s == "x") return DistanceMetric::x;
  if (s == "rise") return DistanceMetric::rise;
  if (s == "horizontal") return DistanceMetric::horizontal;
  if (s == "path") return DistanceMetric::path;
  return DistanceMetric::euclidean;
}
SolverMethod method_from(const std::string& s) {
  if (s == "adams") return SolverMethod::adams;
  if (s == "rk45") return SolverMethod::rk45;
  return SolverMethod::bdf;
}

void read_snake(FieldReader& top, SnakeSpec& s, std::vector<FieldError>& errors) {
  FieldReader r(top.object("snake"), "snake", errors);
  SnakeParams& p = s.params;
  p.links = r.integer("links", p.links, 2, 200);
  p.link_length_m = r.number("link_length_m", p.link_length_m, {0, 10, true});
  p.link_mass_kg = r.number("link_mass_kg", p.link_mass_kg, {0, 1000, true});
  p.ct = r.number("ct", p.ct, {0, 1e4});
  p.cn = r.number("cn", p.cn, {0, 1e4});
  p.mu_n = r.number("mu_n", p.mu_n, {0, 1e4});
  p.lambda1 = r.number("lambda1", p.lambda1, {0, 1e3});
  p.lambda2 = r.number("lambda2", p.lambda2, {0, 1e3});
  p.lambda3 = r.number("lambda3", p.lambda3, {0, 1e3});
  s.kp = r.number("kp", s.kp, {0, 1e6});
  s.kd = r.number("kd", s.kd, {0, 1e5});
  const auto cur = r.numbers("current_m_s", {p.current_m_s[0], p.current_m_s[1]}, 2, {-10, 10});
  p.current_m_s = {cur[0], cur[1]};
  r.finish();
}

void read_gait(FieldReader& top, SnakeSpec& s, std::vector<FieldError>& errors) {
  FieldReader r(top.object("gait"), "gait", errors);
  GaitSpec& g = s.gait;
  g.pattern = pattern_from(r.choice("pattern", pattern_name(g.pattern), {"lateral", "eel", "custom"}));
  g.alpha_deg = r.number("alpha_deg", g.alpha_deg, {-180, 180});
  g.omega_deg_s = r.number("omega_deg_s", g.omega_deg_s, {0, 3600, true});
  g.delta_deg = r.number("delta_deg", g.delta_deg, {-360, 360});
  g.gamma_deg = r.number("gamma_deg", g.gamma_deg, {-180, 180});
  const std::size_t joints = static_cast<std::size_t>(s.params.links - 1);
  if (g.pattern == GaitPattern::custom) {
    if (!r.has("profile"))
      r.fail("profile", nullptr, "required for pattern \"custom\": " + std::to_string(joints) + " numbers g(i,n)");
    g.profile = r.numbers("profile", std::vector<double>(joints, 1.0), joints, {-10, 10});
  } else if (const auto* v = r.raw("profile")) {
    r.fail("profile", *v, "only for pattern \"custom\"");
  }
  r.finish();
}

void read_rov(FieldReader& top, RovSpec& s, std::vector<FieldError>& errors) {
  {
    FieldReader r(top.object("rov"), "rov", errors);
    RovParams& p = s.params;
    p.mass_kg = r.number("mass_kg", p.mass_kg, {0, 1e7, true});
    const double wdefault = p.mass_kg * p.gravity_m_s2;
    p.weight_n = r.number("weight_n", wdefault, {0, 1e9});
    p.buoyancy_n = r.number("buoyancy_n", wdefault, {0, 1e9});
    p.rg_m = to_eigen<3>(r.numbers("rg_m", {p.rg_m[0], p.rg_m[1], p.rg_m[2]}, 3, {-100, 100}));
    p.rb_m = to_eigen<3>(r.numbers("rb_m", {p.rb_m[0], p.rb_m[1], p.rb_m[2]}, 3, {-100, 100}));
    if (auto m = r.matrix("M", 6)) {
      const Matrix6d M = matrix_from(*m);
      Eigen::LLT<Matrix6d> llt(0.5 * (M + M.transpose()));
      if (llt.info() != Eigen::Success || (M - M.transpose()).cwiseAbs().maxCoeff() > 1e-9 * M.cwiseAbs().maxCoeff())
        r.fail("M", matrix_json(M), "symmetric positive definite");
      else
        p.M = M;
    }
    if (auto d = r.matrix("D", 6)) p.D = matrix_from(*d);
    p.coriolis = r.choice("coriolis", "full", {"full", "rigid_body"}) == "rigid_body" ? CoriolisModel::rigid_body
                                                                                      : CoriolisModel::full;
    r.finish();
  }
  {
    FieldReader r(top.object("thrust"), "thrust", errors);
    s.tau = to_eigen<6>(r.numbers("tau", to_vec(s.tau), 6, {-1e7, 1e7}));
    r.finish();
  }
  {
    FieldReader r(top.object("initial"), "initial", errors);
    std::vector<double> pose = r.numbers("pose", to_vec(s.initial_pose), 6, {-1e6, 1e6});
    for (int i = 3; i < 6; ++i)
      if (std::abs(pose[i]) > 360) {
        r.fail("pose[" + std::to_string(i) + "]", pose[i], "-360 <= angle_deg <= 360");
        pose[i] = 0;
      }
    s.initial_pose = to_eigen<6>(pose);
    s.initial_velocity = to_eigen<6>(r.numbers("velocity", to_vec(s.initial_velocity), 6, {-1e4, 1e4}));
    r.finish();
  }
}

}  // namespace

RunSpec parse_run_request(const json& request) {
  std::vector<FieldError> errors;
  RunSpec spec;
  if (!request.is_object()) throw ProblemError(invalid_fields({{"", request, "the request must be a JSON object"}}));
  FieldReader top(&request, "", errors);
  const std::string robot = top.choice("robot", "snake", {"snake", "rov"});
  spec.robot = robot == "rov" ? RobotKind::rov : RobotKind::snake;
  const bool snake = spec.robot == RobotKind::snake;
  if (snake) {
    read_snake(top, spec.snake, errors);
    read_gait(top, spec.snake, errors);
  } else {
    read_rov(top, spec.rov, errors);
  }
  // Sections of the other robot are errors, not silently ignored.
  for (const char* k : snake ? std::vector<const char*>{"rov", "thrust", "initial"}
                             : std::vector<const char*>{"snake", "gait"})
    if (top.has(k)) top.fail(k, request.at(k), std::string("not valid for robot \"") + robot + "\"");

  {
    FieldReader r(top.object("stop"), "stop", errors);
    spec.stop.distance_m = r.number("distance_m", 4.0, {0, 1e5, true});
    const std::vector<std::string> metrics = snake ? std::vector<std::string>{"euclidean", "x", "horizontal", "path"}
                                                   : std::vector<std::string>{"euclidean", "x", "rise", "horizontal", "path"};
    spec.stop.metric = metric_from(r.choice("metric", snake ? "euclidean" : "rise", metrics));
    spec.stop.max_time_s = r.number("max_time_s", snake ? 1000.0 : 600.0, {0, 1e6, true});
    r.finish();
  }
  {
    FieldReader r(top.object("solver"), "solver", errors);
    spec.solver.method = method_from(r.choice("method", "bdf", {"bdf", "adams", "rk45"}));
    spec.solver.rtol = r.number("rtol", 1e-8, {1e-14, 1, false, true});
    spec.solver.atol = r.number("atol", 1e-8, {1e-16, 1});
    spec.solver.max_step_s = r.number("max_step_s", 0.0, {0, 1e6});
    spec.solver.max_steps = r.integer("max_steps", 20'000'000, 1, 100'000'000);
    r.finish();
  }
  {
    FieldReader r(top.object("output"), "output", errors);
    spec.output.rate_hz = r.number("rate_hz", 50.0, {0, 1000});
    r.finish();
  }
  top.finish();
  if (!errors.empty()) throw ProblemError(invalid_fields(std::move(errors)));
  return spec;
}

RunSpec parse_run_request_text(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw ProblemError(malformed_json(e.what()));
  }
  return parse_run_request(j);
}

json normalized_request(const RunSpec& spec) {
  json j;
  j["robot"] = to_string(spec.robot);
  if (spec.robot == RobotKind::snake) {
    const auto& s = spec.snake;
    const auto& p = s.params;
    j["snake"] = {{"links", p.links},       {"link_length_m", p.link_length_m}, {"link_mass_kg", p.link_mass_kg},
                  {"ct", p.ct},             {"cn", p.cn},                       {"mu_n", p.mu_n},
                  {"lambda1", p.lambda1},   {"lambda2", p.lambda2},             {"lambda3", p.lambda3},
                  {"kp", s.kp},             {"kd", s.kd},                       {"current_m_s", {p.current_m_s[0], p.current_m_s[1]}}};
    j["gait"] = {{"pattern", pattern_name(s.gait.pattern)}, {"alpha_deg", s.gait.alpha_deg},
                 {"omega_deg_s", s.gait.omega_deg_s},       {"delta_deg", s.gait.delta_deg},
                 {"gamma_deg", s.gait.gamma_deg}};
    if (s.gait.pattern == GaitPattern::custom) j["gait"]["profile"] = s.gait.profile;
  } else {
    const auto& r = spec.rov;
    const auto& p = r.params;
    j["rov"] = {{"mass_kg", p.mass_kg},
                {"weight_n", p.weight_n},
                {"buoyancy_n", p.buoyancy_n},
                {"rg_m", {p.rg_m[0], p.rg_m[1], p.rg_m[2]}},
                {"rb_m", {p.rb_m[0], p.rb_m[1], p.rb_m[2]}},
                {"M", matrix_json(p.M)},
                {"D", matrix_json(p.D)},
                {"coriolis", p.coriolis == CoriolisModel::full ? "full" : "rigid_body"}};
    j["thrust"] = {{"tau", to_vec(r.tau)}};
    j["initial"] = {{"pose", to_vec(r.initial_pose)}, {"velocity", to_vec(r.initial_velocity)}};
  }
  j["stop"] = {{"distance_m", spec.stop.distance_m}, {"metric", to_string(spec.stop.metric)},
               {"max_time_s", spec.stop.max_time_s}};
  j["solver"] = {{"method", to_string(spec.solver.method)}, {"rtol", spec.solver.rtol}, {"atol", spec.solver.atol},
                 {"max_step_s", spec.solver.max_step_s}, {"max_steps", spec.solver.max_steps}};
  j["output"] = {{"rate_hz", spec.output.rate_hz}};
  return j;
}

std::string request_hash(const RunSpec& spec) {
  const std::string text = normalized_request(spec).dump();
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace eelab::api
