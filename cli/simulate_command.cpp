#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "api/field_path.hpp"
#include "api/input_file.hpp"
#include "api/json_text.hpp"
#include "api/presets.hpp"
#include "api/problem.hpp"
#include "api/run_request_json.hpp"
#include "api/run_result_json.hpp"
#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "cli/usage.hpp"
#include "sim/simulate.hpp"

namespace eelab::cli {

namespace {

const char* kSimulateHelp = R"(Usage: eelab simulate [FILE|-] [options]

Reads one run request (JSON; FILE, or stdin for "-"), runs it and prints one result document.
Omitted fields take the paper's defaults; unknown fields are errors.

Options:
  --preset snake|rov     start from the paper's snake or ROV set-up (instead of FILE)
  --set PATH=VALUE       override one field, e.g. --set gait.alpha_deg=40 --set thrust.tau[0]=3000
                         (VALUE is JSON if it parses as JSON, else a string; "links=5" means snake.links)
  --samples FILE.csv     also write the sampled time series (output.rate_hz) as CSV
  --pretty               indent the result
  --print-request        print the normalized request (every default filled in) instead of running
  --help                 this text

Request fields (units in the names; angles in degrees):
  robot                  "snake" (default) | "rov"
 snake robot
  snake.links            2..200 links (10)
  snake.link_length_m    link length 2l (0.28)         snake.link_mass_kg  m (0.6597)
  snake.ct, snake.cn     drag coefficients (0.2639, 8.4)
  snake.mu_n             added mass (0.3958)           snake.lambda1..3    fluid torque coefficients
  snake.kp, snake.kd     joint PD gains (200, 5)       snake.current_m_s   [Vx, Vy] (0, 0), |V| <= 10
  gait.pattern           "lateral" | "eel" | "custom"  gait.profile        g(i,n), n-1 values (custom only)
  gait.alpha_deg         amplitude, |alpha| <= 180 (30)
  gait.omega_deg_s       frequency, 0 < omega <= 3600 (120)
  gait.delta_deg         phase shift, |delta| <= 360 (40)   gait.gamma_deg  offset, |gamma| <= 180 (0)
 ROV
  rov.mass_kg (3184), rov.weight_n, rov.buoyancy_n (m*9.81), rov.rg_m, rov.rb_m [m] (the paper's)
  rov.M, rov.D           6x6 inertia (symmetric positive definite) and damping (the paper's)
  rov.coriolis           "full" (m2c of M) | "rigid_body"
  thrust.tau             [N, N, N, N m, N m, N m] body frame ([2000, 0, 0, 0, 0, 0])
  initial.pose           [x, y, z m, roll, pitch, yaw deg] (zeros)
  initial.velocity       [u, v, w m/s, p, q, r deg/s] ([0, 0, -2, 0, 0, 0])
 both
  stop.distance_m        distance to cover, > 0 (4)
  stop.metric            "euclidean" | "x" | "horizontal" | "path" | "rise" (ROV only)
                         (default: euclidean for the snake, rise for the ROV)
  stop.max_time_s        time limit, > 0 (1000 snake, 600 ROV)
  solver.method          "radau" (Radau IIA order 5, stiff; the default) | "bdf" (CVODES, stiff)
                         | "adams" (CVODES) | "rk45" (Dormand-Prince, Boost.Odeint)
  solver.rtol, solver.atol   tolerances (1e-8, 1e-8); 1e-14 <= rtol < 1
  solver.max_step_s      0 = no limit            solver.max_steps  (20000000)
  output.rate_hz         sample rate of the time series, 0..1000 (50; 0 = none)
  mission.battery_wh     battery energy [Wh], > 0 (100)   mission.hotel_w  hotel load [W], >= 0 (5)
  mission.propulsion_efficiency  electrical -> actuator, 0 < eta <= 1 (0.5)
  mission.regeneration   true: negative power charges the battery (false)
                         (a "mission" section adds "endurance" to the result; docs/mission.md)

Result: status (completed | time_limit | diverged), time_s, distance_m, energy_j (signed, J),
energy_abs_j, energy_positive_j, cot = energy_j / (m g d), mean_power_w, mean_speed_m_s,
max_speed_m_s, energy_balance_residual, energy_balance {...}, solver {...}, final {...},
snake: cycle_energy_j, cycle_power_w, per_joint_energy_j; ROV: max_surge_m_s, per_dof_energy_j.
With a mission: endurance {range_m, endurance_s, propulsion_j_per_m, hotel_j_per_m, total_j_per_m,
hotel_share, propulsion_energy_j}.
)";

int fail(const api::Problem& p) { return print_problem(p); }

api::Problem usage(const std::string& detail) { return usage_problem(detail, "simulate"); }

}  // namespace

int simulate_command(const std::vector<std::string>& args) {
  std::string file, preset, samples_path;
  std::vector<std::pair<std::string, std::string>> sets;
  bool pretty = false, print_request = false;
  try {
    OptionReader r(args, "simulate");
    while (r.next()) {
      if (r.is_help()) {
        std::cout << kSimulateHelp;
        return 0;
      } else if (r.is({"--pretty"})) {
        pretty = true;
      } else if (r.is({"--print-request"})) {
        print_request = true;
      } else if (r.is({"--preset"})) {
        preset = r.value();
      } else if (r.is({"--samples"})) {
        samples_path = r.value();
      } else if (r.is({"--set"})) {
        sets.push_back(r.path_value());
      } else if (r.is_option()) {
        r.fail("unknown option \"" + r.arg() + "\"");
      } else if (file.empty()) {
        file = r.arg();
      } else {
        r.fail("more than one request file given");
      }
    }
    if (!file.empty() && !preset.empty()) return fail(usage("give either FILE or --preset, not both"));
    if (file.empty() && preset.empty()) return fail(usage("no request: give FILE, - for stdin, or --preset"));

    nlohmann::json request;
    if (!preset.empty()) {
      const nlohmann::json* named = api::preset_named(preset);
      if (!named) return fail(usage("unknown preset \"" + preset + "\" (" + api::preset_list() + ")"));
      request = *named;
    } else {
      const api::InputFile in = api::read_input_file(file);
      if (!in.ok()) return fail(usage("cannot read \"" + file + "\": " + in.error));
      api::JsonText parsed = api::parse_json_text(in.text);
      if (!parsed.ok()) return fail(api::malformed_json(parsed.error));
      request = std::move(parsed.value);
    }
    if (!sets.empty()) {
      const nlohmann::json defaults = api::default_request_for(request);
      for (const auto& [path, text] : sets) {
        try {
          api::set_field(request, path, api::parse_value(text), defaults);
        } catch (const std::exception& e) {
          return fail(usage(std::string("--set ") + path + ": " + e.what()));
        }
      }
    }
    const RunSpec spec = api::parse_run_request(request);
    if (print_request) {
      std::cout << api::normalized_request(spec).dump(pretty ? 2 : -1) << "\n";
      return 0;
    }
    RunHooks hooks;
    hooks.keep_samples = !samples_path.empty();
    const RunResult result = simulate(spec, hooks);
    if (!samples_path.empty()) {
      std::ofstream out(samples_path);
      if (!out) return fail(usage("cannot write \"" + samples_path + "\""));
      api::write_samples_csv(out, result.samples);
    }
    std::cout << api::result_json(spec, result).dump(pretty ? 2 : -1) << "\n";
    return result.status == RunStatus::diverged ? 3 : 0;
  } catch (const api::ProblemError& e) {
    return fail(e.problem());
  }
}

}  // namespace eelab::cli
