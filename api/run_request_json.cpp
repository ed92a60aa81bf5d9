#include "api/run_request_json.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "api/field_reader.hpp"
#include "api/json_text.hpp"
#include "api/robot_registry.hpp"

namespace eelab::api {

using nlohmann::json;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
const Range kNonNegative{0, 1e9};
const Range kPositive{0, 1e9, true};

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
  if (s == "radau") return SolverMethod::radau;
  return SolverMethod::bdf;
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
  const RobotDescriptor& robot = api::robot(spec.robot);
  InputEvent drive = robot.initial_drive(spec);  // the drive before each event: the request's, then each event's
  double last_t = 0.0;
  for (std::size_t i = 0; i < ev->size(); ++i) {
    const std::string path = "events[" + std::to_string(i) + "]";
    FieldReader r(&(*ev)[i], path, errors);
    const double t_s = r.number("t_s", -1.0, {last_t, 1e6});
    last_t = std::max(last_t, t_s);
    InputEvent e = robot.read_change(r, path, spec, drive, false, errors);
    e.t_s = t_s;
    drive.merge(e);
    r.finish();
    spec.events.push_back(e);
  }
}

}  // namespace

RunSpec parse_run_request(const json& request) {
  std::vector<FieldError> errors;
  RunSpec spec;
  if (!request.is_object()) throw ProblemError(invalid_fields({{"", request, "the request must be a JSON object"}}));
  FieldReader top(&request, "", errors);
  const RobotDescriptor* robot = find_robot(top.choice("robot", robots().front()->name(), robot_names()));
  if (!robot) robot = robots().front();  // an invalid name is an error already; the default robot reads on
  spec.robot = robot->kind;
  robot->read(top, spec, errors);
  // Sections of the other robots are errors, not silently ignored.
  for (const RobotDescriptor* other : robots())
    if (other != robot)
      for (const std::string& k : other->sections)
        if (top.has(k.c_str()))
          top.fail(k, request.at(k), std::string("not valid for robot \"") + robot->name() + "\"");

  {
    FieldReader r(top.object("stop"), "stop", errors);
    spec.stop.distance_m = r.number("distance_m", 4.0, {0, 1e5, true});
    spec.stop.metric = metric_from(r.choice("metric", robot->default_metric, robot->metrics));
    spec.stop.max_time_s = r.number("max_time_s", robot->default_max_time_s, {0, 1e6, true});
    r.finish();
  }
  {
    FieldReader r(top.object("solver"), "solver", errors);
    spec.solver.method = method_from(r.choice("method", "radau", {"bdf", "adams", "rk45", "radau"}));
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

InputEvent initial_drive(const RunSpec& spec) { return robot(spec.robot).initial_drive(spec); }

InputEvent parse_input_change(const json& body, const RunSpec& spec, const InputEvent& drive) {
  std::vector<FieldError> errors;
  if (!body.is_object()) throw ProblemError(invalid_fields({{"", body, "the body must be a JSON object"}}));
  FieldReader r(&body, "", errors);
  InputEvent e = robot(spec.robot).read_change(r, "", spec, drive, true, errors);
  r.finish();
  if (!errors.empty()) throw ProblemError(invalid_fields(std::move(errors)));
  return e;
}

RunSpec parse_run_request_text(const std::string& text) { return parse_run_request(parse_json_or_problem(text)); }

json normalized_request(const RunSpec& spec) {
  json j;
  const RobotDescriptor& robot = api::robot(spec.robot);
  j["robot"] = robot.name();
  robot.write(spec, j);
  j["stop"] = {{"distance_m", spec.stop.distance_m},
               {"metric", to_string(spec.stop.metric)},
               {"max_time_s", spec.stop.max_time_s}};
  j["solver"] = {{"method", to_string(spec.solver.method)},
                 {"rtol", spec.solver.rtol},
                 {"atol", spec.solver.atol},
                 {"max_step_s", spec.solver.max_step_s},
                 {"max_steps", spec.solver.max_steps}};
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
      robot.write_change(e, ej);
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
