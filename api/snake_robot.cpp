// The snake robot's descriptor: its "snake" and "gait" request sections, its gait input changes,
// its result fields, its live frames (link poses and joint angles) and its dashboard fields.
#include <stdexcept>

#include "api/robot_registry.hpp"
#include "api/run_request_json.hpp"
#include "api/vector_json.hpp"
#include "models/angles.hpp"
#include "sim/snake_system.hpp"

namespace eelab::api {

using nlohmann::json;

namespace {

// The limits of the fields, shared by the reader and the dashboard's description.
constexpr int kMinLinks = 2, kMaxLinks = 200;
const Range kLinkLength{0, 10, true}, kLinkMass{0, 1000, true}, kDrag{0, 1e4}, kLambda{0, 1e3};
const Range kKp{0, 1e6}, kKd{0, 1e5}, kCurrent{-10, 10};
const Range kAlpha{-180, 180}, kOmega{0, 3600, true}, kDelta{-360, 360}, kGamma{-180, 180}, kProfile{-10, 10};
const Range kBlend{0, 1000};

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

void read_snake(FieldReader& top, SnakeSpec& s, std::vector<FieldError>& errors) {
  FieldReader r(top.object("snake"), "snake", errors);
  SnakeParams& p = s.params;
  p.links = r.integer("links", p.links, kMinLinks, kMaxLinks);
  p.link_length_m = r.number("link_length_m", p.link_length_m, kLinkLength);
  p.link_mass_kg = r.number("link_mass_kg", p.link_mass_kg, kLinkMass);
  p.ct = r.number("ct", p.ct, kDrag);
  p.cn = r.number("cn", p.cn, kDrag);
  p.mu_n = r.number("mu_n", p.mu_n, kDrag);
  p.lambda1 = r.number("lambda1", p.lambda1, kLambda);
  p.lambda2 = r.number("lambda2", p.lambda2, kLambda);
  p.lambda3 = r.number("lambda3", p.lambda3, kLambda);
  s.kp = r.number("kp", s.kp, kKp);
  s.kd = r.number("kd", s.kd, kKd);
  const auto cur = r.numbers("current_m_s", {p.current_m_s[0], p.current_m_s[1]}, 2, kCurrent);
  p.current_m_s = {cur[0], cur[1]};
  r.finish();
}

// Reads a gait object at `path` over the values in `g` (defaults, or the gait before an event).
void read_gait_object(const json* obj, const std::string& path, int links, GaitSpec& g,
                      std::vector<FieldError>& errors) {
  FieldReader r(obj, path, errors);
  g.pattern = pattern_from(r.choice("pattern", pattern_name(g.pattern), {"lateral", "eel", "custom"}));
  g.alpha_deg = r.number("alpha_deg", g.alpha_deg, kAlpha);
  g.omega_deg_s = r.number("omega_deg_s", g.omega_deg_s, kOmega);
  g.delta_deg = r.number("delta_deg", g.delta_deg, kDelta);
  g.gamma_deg = r.number("gamma_deg", g.gamma_deg, kGamma);
  const std::size_t joints = static_cast<std::size_t>(links - 1);
  if (g.pattern == GaitPattern::custom) {
    if (!r.has("profile") && g.profile.size() != joints)
      r.fail("profile", nullptr, "required for pattern \"custom\": " + std::to_string(joints) + " numbers g(i,n)");
    g.profile = r.numbers("profile", g.profile.size() == joints ? g.profile : std::vector<double>(joints, 1.0), joints,
                          kProfile);
  } else {
    if (const auto* v = r.raw("profile")) r.fail("profile", *v, "only for pattern \"custom\"");
    g.profile.clear();
  }
  r.finish();
}

void read(FieldReader& top, RunSpec& spec, std::vector<FieldError>& errors) {
  read_snake(top, spec.snake, errors);
  read_gait_object(top.object("gait"), "gait", spec.snake.params.links, spec.snake.gait, errors);
}

void write(const RunSpec& spec, json& j) {
  const auto& s = spec.snake;
  const auto& p = s.params;
  j["snake"] = {{"links", p.links},
                {"link_length_m", p.link_length_m},
                {"link_mass_kg", p.link_mass_kg},
                {"ct", p.ct},
                {"cn", p.cn},
                {"mu_n", p.mu_n},
                {"lambda1", p.lambda1},
                {"lambda2", p.lambda2},
                {"lambda3", p.lambda3},
                {"kp", s.kp},
                {"kd", s.kd},
                {"current_m_s", {p.current_m_s[0], p.current_m_s[1]}}};
  j["gait"] = gait_json(s.gait);
}

// {"gait": {...}, "blend_s": s}: the gait fields given change, blended over blend_s.
InputEvent read_change(FieldReader& r, const std::string&, const RunSpec& spec, const InputEvent& drive, bool live,
                       std::vector<FieldError>& errors) {
  InputEvent e;
  e.blend_s = r.number("blend_s", 0.5, kBlend);
  const json* g = r.object("gait");
  if (!g)
    r.fail("gait", nullptr,
           live ? "required: the gait values to change (alpha_deg, omega_deg_s, delta_deg, gamma_deg, pattern)"
                : "required: the gait values that change");
  GaitSpec gait = drive.gait ? *drive.gait : spec.snake.gait;
  read_gait_object(g, r.field("gait"), spec.snake.params.links, gait, errors);
  e.gait = gait;
  return e;
}

InputEvent drive_of(const RunSpec& spec) {
  InputEvent d;
  d.gait = spec.snake.gait;
  return d;
}

void write_change(const InputEvent& e, json& out) {
  if (!e.gait) return;
  out["blend_s"] = e.blend_s;
  out["gait"] = gait_json(*e.gait);
}

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

void write_result(const RunResult& r, json& j) {
  const Sample& f = r.final_sample;
  j["final"] = {{"x_m", f.x_m}, {"y_m", f.y_m}, {"heading_deg", f.yaw_rad * kRadToDeg}};
  j["cycle_energy_j"] = optional_number(r.cycle_energy_j);
  j["cycle_power_w"] = optional_number(r.cycle_power_w);
  j["max_forward_speed_m_s"] = r.max_forward_speed_m_s;
  j["per_joint_energy_j"] = r.breakdown_energy_j;
}

// x_m, y_m, heading_deg; links: [X, Y, θ (deg)] per link; joints_deg: φ per joint.
void write_frame(const RobotSystem& system, const Sample& s, const double* x, json& f) {
  const auto& snake = dynamic_cast<const SnakeSystem&>(system);
  Eigen::VectorXd X, Y, theta;
  snake.link_poses(x, X, Y, theta);
  const Eigen::VectorXd phi = snake.joint_angles(x);
  json links = json::array();
  for (Eigen::Index i = 0; i < X.size(); ++i) links.push_back({X[i], Y[i], theta[i] * kRadToDeg});
  json joints = json::array();
  for (Eigen::Index i = 0; i < phi.size(); ++i) joints.push_back(phi[i] * kRadToDeg);
  f["x_m"] = s.x_m;
  f["y_m"] = s.y_m;
  f["heading_deg"] = s.yaw_rad * kRadToDeg;
  f["links"] = std::move(links);
  f["joints_deg"] = std::move(joints);
}

void write_hello(const RunSpec& spec, json& h) {
  h["links"] = spec.snake.params.links;
  h["link_length_m"] = spec.snake.params.link_length_m;
}

json preset() {
  RunSpec spec;  // the defaults are the paper's: n = 10, lateral undulation, α = 30°, ω = 120°/s, δ = 40°, 4 m
  spec.robot = RobotKind::snake;
  return normalized_request(spec);
}

// The fields one a line, as a table.
// clang-format off
std::vector<RobotField> fields() {
  const Range links{kMinLinks, kMaxLinks};
  std::vector<RobotField> f = {
      {.path = "snake.links", .key = "links", .label = "Links", .unit = "count", .type = "integer", .range = links,
       .symbol = "n", .sweep = sweep_list("5, 10, 20"), .base = true, .axis = "links"},
      {.path = "gait.pattern", .key = "pattern", .label = "Gait pattern", .type = "choice",
       .choices = {{"lateral", "lateral undulation"}, {"eel", "eel-like"}, {"custom", "custom amplitude profile"}},
       .symbol = "pattern", .sweep = sweep_list("lateral, eel"), .base = json{{"choices", json::array({"lateral", "eel"})}}},
      {.path = "gait.profile", .key = "profile", .label = "Amplitude profile g(i, n)",
       .unit = "one factor per joint, n − 1 numbers, comma-separated; joint i swings α·g(i, n)", .type = "list",
       .range = kProfile, .when = std::pair<std::string, std::string>{"gait.pattern", "custom"},
       .length_from = RobotField::LengthFrom{"snake.links", -1, 1.0}},
      {.path = "gait.alpha_deg", .key = "alpha", .label = "α amplitude", .unit = "deg", .type = "number", .range = kAlpha,
       .symbol = "α", .sweep = sweep_range(20, 40, 3, true), .live = slider(0, 90, 1, "alpha", 0.5)},
      {.path = "gait.omega_deg_s", .key = "omega", .label = "ω angular frequency", .unit = "deg/s", .type = "number", .range = kOmega,
       .symbol = "ω", .sweep = sweep_range(60, 180, 3, true), .live = slider(10, 360, 5, "omega", 0.5)},
      {.path = "gait.delta_deg", .key = "delta", .label = "δ phase offset", .unit = "deg", .type = "number", .range = kDelta,
       .symbol = "δ", .sweep = sweep_range(20, 60, 3), .live = slider(0, 180, 1, "delta", 0.5)},
      {.path = "gait.gamma_deg", .key = "gamma", .label = "γ joint offset", .unit = "deg", .type = "number", .range = kGamma,
       .symbol = "γ", .sweep = sweep_range(-10, 10, 3), .live = slider(-30, 30, 1, "gamma", 0.5)},
      {.path = "snake.kp", .key = "kp", .label = "kp joint gain", .unit = "N·m/rad", .type = "number", .range = kKp, .symbol = "kp", .sweep = sweep_range(100, 300, 3)},
      {.path = "snake.kd", .key = "kd", .label = "kd joint gain", .unit = "N·m·s/rad", .type = "number", .range = kKd, .symbol = "kd", .sweep = sweep_range(2, 8, 3)},
      {.path = "snake.current_m_s[0]", .key = "vx", .label = "Current Vx", .unit = "m/s", .type = "number", .range = kCurrent},
      {.path = "snake.current_m_s[1]", .key = "vy", .label = "Current Vy", .unit = "m/s", .type = "number", .range = kCurrent},
      {.path = "snake.link_length_m", .key = "link_length", .label = "Link length 2l", .unit = "m", .type = "number", .range = kLinkLength, .form = false},
      {.path = "snake.link_mass_kg", .key = "link_mass", .label = "Link mass m", .unit = "kg", .type = "number", .range = kLinkMass, .form = false},
      {.path = "snake.ct", .key = "ct", .label = "Tangential drag ct", .unit = "N·s/m, N·s²/m²", .type = "number", .range = kDrag, .form = false},
      {.path = "snake.cn", .key = "cn", .label = "Normal drag cn", .unit = "N·s/m, N·s²/m²", .type = "number", .range = kDrag, .form = false},
      {.path = "snake.mu_n", .key = "mu_n", .label = "Added mass μn", .unit = "kg", .type = "number", .range = kDrag, .form = false},
      {.path = "snake.lambda1", .key = "lambda1", .label = "Added inertia λ1", .unit = "kg·m²", .type = "number", .range = kLambda, .form = false},
      {.path = "snake.lambda2", .key = "lambda2", .label = "Linear fluid torque λ2", .unit = "N·m·s", .type = "number", .range = kLambda, .form = false},
      {.path = "snake.lambda3", .key = "lambda3", .label = "Quadratic fluid torque λ3", .unit = "N·m·s²", .type = "number", .range = kLambda, .form = false},
  };
  return f;
}
// clang-format on

}  // namespace

json gait_json(const GaitSpec& g) {
  json j = {{"pattern", pattern_name(g.pattern)},
            {"alpha_deg", g.alpha_deg},
            {"omega_deg_s", g.omega_deg_s},
            {"delta_deg", g.delta_deg},
            {"gamma_deg", g.gamma_deg}};
  if (g.pattern == GaitPattern::custom) j["profile"] = g.profile;
  return j;
}

const RobotDescriptor& snake_robot() {
  static const RobotDescriptor d{
      .kind = RobotKind::snake,
      .title = "Snake robot (n-link, swimming)",
      .sections = {"snake", "gait"},
      .metrics = {"euclidean", "x", "horizontal", "path"},
      .default_metric = "euclidean",
      .default_max_time_s = 1000.0,
      .summary_columns = {"links", "pattern", "alpha_deg", "omega_deg_s", "delta_deg", "gamma_deg"},
      .frame_keys =
          {{"x_m", "pose"}, {"y_m", "pose"}, {"heading_deg", "pose"}, {"links", "links"}, {"joints_deg", "joints"}},
      .hello_keys = {"links", "link_length_m"},
      .fields = fields(),
      .read = read,
      .write = write,
      .initial_drive = drive_of,
      .read_change = read_change,
      .write_change = write_change,
      .write_result = write_result,
      .write_frame = write_frame,
      .write_hello = write_hello,
      .preset = preset,
  };
  return d;
}

}  // namespace eelab::api
