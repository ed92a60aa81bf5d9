#include "api/run_request_json.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "api/field_reader.hpp"
#include "api/json_text.hpp"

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

// Reads a gait object at `path` over the values in `g` (defaults, or the gait before an event).
void read_gait_object(const json* obj, const std::string& path, int links, GaitSpec& g, std::vector<FieldError>& errors) {
  FieldReader r(obj, path, errors);
  g.pattern = pattern_from(r.choice("pattern", pattern_name(g.pattern), {"lateral", "eel", "custom"}));
  g.alpha_deg = r.number("alpha_deg", g.alpha_deg, {-180, 180});
  g.omega_deg_s = r.number("omega_deg_s", g.omega_deg_s, {0, 3600, true});
  g.delta_deg = r.number("delta_deg", g.delta_deg, {-360, 360});
  g.gamma_deg = r.number("gamma_deg", g.gamma_deg, {-180, 180});
  const std::size_t joints = static_cast<std::size_t>(links - 1);
  if (g.pattern == GaitPattern::custom) {
    if (!r.has("profile") && g.profile.size() != joints)
      r.fail("profile", nullptr, "required for pattern \"custom\": " + std::to_string(joints) + " numbers g(i,n)");
    g.profile = r.numbers("profile", g.profile.size() == joints ? g.profile : std::vector<double>(joints, 1.0), joints,
                          {-10, 10});
  } else {
    if (const auto* v = r.raw("profile")) r.fail("profile", *v, "only for pattern \"custom\"");
    g.profile.clear();
  }
  r.finish();
}

void read_gait(FieldReader& top, SnakeSpec& s, std::vector<FieldError>& errors) {
  read_gait_object(top.object("gait"), "gait", s.params.links, s.gait, errors);
}

// "events": [{"t_s": 2.0, "gait": {...}, "blend_s": 0.5}] (snake) or [{"t_s": 2.0, "thrust": {"tau": [...]}}] (ROV),
// in non-decreasing t_s; a gait event changes only the fields it gives.
void read_events(FieldReader& top, RunSpec& spec, std::vector<FieldError>& errors) {
  const json* ev = top.raw("events");
  if (!ev) return;
  if (!ev->is_array() || ev->size() > 1000) {
    top.fail("events", *ev, "an array of at most 1000 input events");
    return;
  }
  const bool snake = spec.robot == RobotKind::snake;
  GaitSpec gait = spec.snake.gait;
  Vector6d tau = spec.rov.tau;
  double last_t = 0.0;
  for (std::size_t i = 0; i < ev->size(); ++i) {
    const std::string path = "events[" + std::to_string(i) + "]";
    FieldReader r(&(*ev)[i], path, errors);
    InputEvent e;
    e.t_s = r.number("t_s", -1.0, {last_t, 1e6});
    last_t = std::max(last_t, e.t_s);
    if (snake) {
      e.blend_s = r.number("blend_s", 0.5, {0, 1000});
      const json* g = r.object("gait");
      if (!g) r.fail("gait", nullptr, "required: the gait values that change");
      read_gait_object(g, path + ".gait", spec.snake.params.links, gait, errors);
      e.gait = gait;
    } else {
      FieldReader t(r.object("thrust"), path + ".thrust", errors);
      if (!t.has("tau")) t.fail("tau", nullptr, "required: the new thrust [N, N, N, N m, N m, N m]");
      tau = to_eigen<6>(t.numbers("tau", to_vec(tau), 6, {-1e7, 1e7}));
      t.finish();
      e.tau = tau;
    }
    r.finish();
    spec.events.push_back(e);
  }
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

json gait_json(const GaitSpec& g) {
  json j = {{"pattern", pattern_name(g.pattern)}, {"alpha_deg", g.alpha_deg}, {"omega_deg_s", g.omega_deg_s},
            {"delta_deg", g.delta_deg}, {"gamma_deg", g.gamma_deg}};
  if (g.pattern == GaitPattern::custom) j["profile"] = g.profile;
  return j;
}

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
  // The samples of a run are held in memory and stored with it: at most kMaxSampleRows, judged
  // from the longest run the request allows (rate_hz · max_time_s; rate 0 keeps none).
  if (spec.output.rate_hz * spec.stop.max_time_s > static_cast<double>(kMaxSampleRows))
    errors.push_back({"output.rate_hz", spec.output.rate_hz,
                      "output.rate_hz * stop.max_time_s <= " + std::to_string(kMaxSampleRows) + " samples (here " +
                          json(spec.output.rate_hz).dump() + " Hz * " + json(spec.stop.max_time_s).dump() +
                          " s): lower output.rate_hz or stop.max_time_s"});
  if (const json* m = top.object("mission")) {
    FieldReader r(m, "mission", errors);
    MissionSpec mission;
    mission.battery_wh = r.number("battery_wh", mission.battery_wh, {0, 1e9, true});
    mission.hotel_w = r.number("hotel_w", mission.hotel_w, {0, 1e9});
    mission.propulsion_efficiency = r.number("propulsion_efficiency", mission.propulsion_efficiency, {0, 1, true});
    mission.regeneration = r.boolean("regeneration", mission.regeneration);
    r.finish();
    spec.mission = mission;
  }
  if (top.has("realtime_factor")) spec.realtime_factor = top.number("realtime_factor", 1.0, {0, 1000, true});
  read_events(top, spec, errors);
  top.finish();
  if (!errors.empty()) throw ProblemError(invalid_fields(std::move(errors)));
  return spec;
}

InputEvent parse_input_change(const json& body, const RunSpec& spec, const GaitSpec& current_gait,
                              const Vector6d& current_tau) {
  std::vector<FieldError> errors;
  if (!body.is_object()) throw ProblemError(invalid_fields({{"", body, "the body must be a JSON object"}}));
  FieldReader r(&body, "", errors);
  InputEvent e;
  if (spec.robot == RobotKind::snake) {
    e.blend_s = r.number("blend_s", 0.5, {0, 1000});
    const json* g = r.object("gait");
    if (!g) r.fail("gait", nullptr, "required: the gait values to change (alpha_deg, omega_deg_s, delta_deg, gamma_deg, pattern)");
    GaitSpec gait = current_gait;
    read_gait_object(g, "gait", spec.snake.params.links, gait, errors);
    e.gait = gait;
  } else {
    FieldReader t(r.object("thrust"), "thrust", errors);
    if (!t.has("tau")) t.fail("tau", nullptr, "required: the new thrust [N, N, N, N m, N m, N m]");
    e.tau = to_eigen<6>(t.numbers("tau", to_vec(current_tau), 6, {-1e7, 1e7}));
    t.finish();
  }
  r.finish();
  if (!errors.empty()) throw ProblemError(invalid_fields(std::move(errors)));
  return e;
}

RunSpec parse_run_request_text(const std::string& text) { return parse_run_request(parse_json_or_problem(text)); }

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
    j["gait"] = gait_json(s.gait);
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
  if (spec.realtime_factor) j["realtime_factor"] = *spec.realtime_factor;
  if (spec.mission)
    j["mission"] = {{"battery_wh", spec.mission->battery_wh},
                    {"hotel_w", spec.mission->hotel_w},
                    {"propulsion_efficiency", spec.mission->propulsion_efficiency},
                    {"regeneration", spec.mission->regeneration}};
  if (!spec.events.empty()) {
    json evs = json::array();
    for (const auto& e : spec.events) {
      json ej = {{"t_s", e.t_s}};
      if (e.gait) {
        ej["blend_s"] = e.blend_s;
        ej["gait"] = gait_json(*e.gait);
      }
      if (e.tau) ej["thrust"] = {{"tau", to_vec(*e.tau)}};
      evs.push_back(ej);
    }
    j["events"] = evs;
  }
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
