// The ROV's descriptor: its "rov", "thrust" and "initial" request sections, its thrust input
// changes, its result fields, its live frames (pose and body-frame velocity) and its dashboard fields.
#include <cmath>

#include "api/robot_registry.hpp"
#include "api/run_request_json.hpp"
#include "api/vector_json.hpp"
#include "models/angles.hpp"
#include "sim/rov_system.hpp"

namespace eelab::api {

using nlohmann::json;

namespace {

// The limits of the fields, shared by the reader and the dashboard's description.
const Range kMass{0, 1e7, true}, kForce{0, 1e9}, kOffset{-100, 100}, kThrust{-1e7, 1e7};
const Range kPose{-1e6, 1e6}, kVelocity{-1e4, 1e4};
constexpr double kMaxAngleDeg = 360;

void read(FieldReader& top, RunSpec& spec, std::vector<FieldError>& errors) {
  RovSpec& s = spec.rov;
  {
    FieldReader r(top.object("rov"), "rov", errors);
    RovParams& p = s.params;
    p.mass_kg = r.number("mass_kg", p.mass_kg, kMass);
    const double wdefault = p.mass_kg * p.gravity_m_s2;
    p.weight_n = r.number("weight_n", wdefault, kForce);
    p.buoyancy_n = r.number("buoyancy_n", wdefault, kForce);
    p.rg_m = to_eigen<3>(r.numbers("rg_m", {p.rg_m[0], p.rg_m[1], p.rg_m[2]}, 3, kOffset));
    p.rb_m = to_eigen<3>(r.numbers("rb_m", {p.rb_m[0], p.rb_m[1], p.rb_m[2]}, 3, kOffset));
    if (auto m = r.matrix("M", 6)) {
      const Matrix6d M = matrix_from<6>(*m);
      Eigen::LLT<Matrix6d> llt(0.5 * (M + M.transpose()));
      if (llt.info() != Eigen::Success || (M - M.transpose()).cwiseAbs().maxCoeff() > 1e-9 * M.cwiseAbs().maxCoeff())
        r.fail("M", matrix_json<6>(M), "symmetric positive definite");
      else p.M = M;
    }
    if (auto d = r.matrix("D", 6)) p.D = matrix_from<6>(*d);
    p.coriolis = r.choice("coriolis", "full", {"full", "rigid_body"}) == "rigid_body" ? CoriolisModel::rigid_body
                                                                                      : CoriolisModel::full;
    r.finish();
  }
  {
    FieldReader r(top.object("thrust"), "thrust", errors);
    s.tau = to_eigen<6>(r.numbers("tau", to_vec(s.tau), 6, kThrust));
    r.finish();
  }
  {
    FieldReader r(top.object("initial"), "initial", errors);
    std::vector<double> pose = r.numbers("pose", to_vec(s.initial_pose), 6, kPose);
    for (int i = 3; i < 6; ++i)
      if (std::abs(pose[i]) > kMaxAngleDeg) {
        r.fail("pose[" + std::to_string(i) + "]", pose[i], "-360 <= angle_deg <= 360");
        pose[i] = 0;
      }
    s.initial_pose = to_eigen<6>(pose);
    s.initial_velocity = to_eigen<6>(r.numbers("velocity", to_vec(s.initial_velocity), 6, kVelocity));
    r.finish();
  }
}

void write(const RunSpec& spec, json& j) {
  const auto& r = spec.rov;
  const auto& p = r.params;
  j["rov"] = {{"mass_kg", p.mass_kg},
              {"weight_n", p.weight_n},
              {"buoyancy_n", p.buoyancy_n},
              {"rg_m", {p.rg_m[0], p.rg_m[1], p.rg_m[2]}},
              {"rb_m", {p.rb_m[0], p.rb_m[1], p.rb_m[2]}},
              {"M", matrix_json<6>(p.M)},
              {"D", matrix_json<6>(p.D)},
              {"coriolis", p.coriolis == CoriolisModel::full ? "full" : "rigid_body"}};
  j["thrust"] = {{"tau", to_vec(r.tau)}};
  j["initial"] = {{"pose", to_vec(r.initial_pose)}, {"velocity", to_vec(r.initial_velocity)}};
}

// {"thrust": {"tau": [...]}}: a step to the new thrust.
InputEvent read_change(FieldReader& r, const std::string&, const RunSpec& spec, const InputEvent& drive, bool,
                       std::vector<FieldError>& errors) {
  InputEvent e;
  FieldReader t(r.object("thrust"), r.field("thrust"), errors);
  if (!t.has("tau")) t.fail("tau", nullptr, "required: the new thrust [N, N, N, N m, N m, N m]");
  e.tau = to_eigen<6>(t.numbers("tau", to_vec(drive.tau ? *drive.tau : spec.rov.tau), 6, kThrust));
  t.finish();
  return e;
}

InputEvent drive_of(const RunSpec& spec) {
  InputEvent d;
  d.tau = spec.rov.tau;
  return d;
}

void write_change(const InputEvent& e, json& out) {
  if (e.tau) out["thrust"] = {{"tau", to_vec(*e.tau)}};
}

void write_result(const RunResult& r, json& j) {
  const Sample& f = r.final_sample;
  j["final"] = {{"x_m", f.x_m},
                {"y_m", f.y_m},
                {"z_m", f.z_m},
                {"roll_deg", f.roll_rad * kRadToDeg},
                {"pitch_deg", f.pitch_rad * kRadToDeg},
                {"yaw_deg", f.yaw_rad * kRadToDeg}};
  j["max_surge_m_s"] = r.max_forward_speed_m_s;
  j["per_dof_energy_j"] = r.breakdown_energy_j;
}

// pose: [x, y, z (m), roll, pitch, yaw (deg)]; velocity: ν = [u, v, w (m/s), p, q, r (deg/s)].
void write_frame(const RobotSystem&, const Sample& s, const double* x, json& f) {
  f["pose"] = {s.x_m, s.y_m, s.z_m, s.roll_rad * kRadToDeg, s.pitch_rad * kRadToDeg, s.yaw_rad * kRadToDeg};
  const Vector6d nu = RovSystem::velocity(x);
  json vel = json::array();
  for (int i = 0; i < 6; ++i) vel.push_back(i < 3 ? nu[i] : nu[i] * kRadToDeg);
  f["velocity"] = std::move(vel);
}

void write_hello(const RunSpec&, json&) {}

json preset() {  // τx = 2000 N, ν(0) = [0 0 −2 0 0 0], 4 m rise
  return normalized_request(parse_run_request(json{{"robot", "rov"}}));
}

// The fields one a line, as a table.
// clang-format off
std::vector<RobotField> fields() {
  using Parts = std::vector<std::pair<std::string, std::string>>;
  return {
      {.path = "thrust.tau", .key = "rov-tau", .label = "Thrust τ", .unit = "N, N, N, N·m, N·m, N·m", .type = "vector",
       .range = kThrust,
       .parts = Parts{{"τ₁ surge force X", "N"}, {"τ₂ sway force Y", "N"}, {"τ₃ heave force Z", "N"},
                      {"τ₄ roll moment K", "N·m"}, {"τ₅ pitch moment M", "N·m"}, {"τ₆ yaw moment N", "N·m"}},
       .legend = "Thrust τ, body frame",
       .symbol = json::array({"τx", "τy", "τz", "τK", "τM", "τN"}),
       .sweep = json::array({sweep_range(1000, 4000, 4, true), sweep_range(-500, 500, 3), sweep_range(-500, 500, 3),
                             sweep_range(-100, 100, 3), sweep_range(-100, 100, 3), sweep_range(-100, 100, 3)}),
       .live = json::array({slider(-5000, 5000, 100, "taux", -1, "τx surge thrust"), nullptr, nullptr, nullptr, nullptr, nullptr})},
      {.path = "initial.pose", .key = "rov-pose", .label = "Initial pose", .unit = "m, m, m, deg, deg, deg",
       .type = "vector", .range = kPose,
       .parts = Parts{{"x north", "m"}, {"y east", "m"}, {"z down", "m"}, {"roll φ", "deg"}, {"pitch θ", "deg"}, {"yaw ψ", "deg"}},
       .legend = "Initial pose (NED)"},
      {.path = "initial.velocity", .key = "rov-vel", .label = "Initial velocity", .unit = "m/s, m/s, m/s, deg/s, deg/s, deg/s",
       .type = "vector", .range = kVelocity,
       .parts = Parts{{"u surge", "m/s"}, {"v sway", "m/s"}, {"w heave", "m/s"}, {"p roll rate", "deg/s"}, {"q pitch rate", "deg/s"}, {"r yaw rate", "deg/s"}},
       .legend = "Initial velocity, body frame"},
      {.path = "stop.metric", .key = "metric", .label = "Distance metric", .type = "choice",
       .choices = {{"rise", "rise (upward, −z)"}, {"euclidean", "euclidean"}, {"x", "x (north)"},
                   {"horizontal", "horizontal"}, {"path", "path length"}}},
      {.path = "rov.mass_kg", .key = "mass", .label = "Mass m", .unit = "kg", .type = "number", .range = kMass, .form = false},
      {.path = "rov.weight_n", .key = "weight", .label = "Weight W", .unit = "N", .type = "number", .range = kForce, .form = false},
      {.path = "rov.buoyancy_n", .key = "buoyancy", .label = "Buoyancy B", .unit = "N", .type = "number", .range = kForce, .form = false},
      {.path = "rov.rg_m", .key = "rg", .label = "Centre of gravity r_g", .unit = "m", .type = "vector", .range = kOffset,
       .parts = Parts{{"x", "m"}, {"y", "m"}, {"z", "m"}}, .legend = "Centre of gravity, body frame", .form = false},
      {.path = "rov.rb_m", .key = "rb", .label = "Centre of buoyancy r_b", .unit = "m", .type = "vector", .range = kOffset,
       .parts = Parts{{"x", "m"}, {"y", "m"}, {"z", "m"}}, .legend = "Centre of buoyancy, body frame", .form = false},
      {.path = "rov.M", .key = "M", .label = "Inertia matrix M (incl. added mass)", .unit = "kg, kg·m, kg·m²",
       .type = "matrix", .form = false},
      {.path = "rov.D", .key = "D", .label = "Linear damping D", .unit = "N·s/m, N·m·s", .type = "matrix", .form = false},
      {.path = "rov.coriolis", .key = "coriolis", .label = "Coriolis model", .type = "choice",
       .choices = {{"full", "full (rigid body and added mass)"}, {"rigid_body", "rigid body only"}}, .form = false},
  };
}
// clang-format on

}  // namespace

const RobotDescriptor& rov_robot() {
  static const RobotDescriptor d{
      .kind = RobotKind::rov,
      .title = "ROV (6-DOF)",
      .sections = {"rov", "thrust", "initial"},
      .metrics = {"euclidean", "x", "rise", "horizontal", "path"},
      .default_metric = "rise",
      .default_max_time_s = 600.0,
      .summary_columns = {"tau_x_n"},
      .frame_keys = {{"pose", "pose"}, {"velocity", "pose"}},
      .hello_keys = {},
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
