#pragma once
// The robot registry, JSON side: one descriptor per robot type (sim/robot_registry.hpp holds its
// system factory), with everything the request, the result, the live stream, the store's summary
// and the dashboard need of that robot. Code outside the registry asks the descriptor of a
// RobotKind or a name; it does not branch on the robot type. GET /api/v1/robots serves
// robots_json(). A robot's descriptor is its api/<robot>_robot.cpp, listed once in
// api/robot_registry.cpp.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "api/field_reader.hpp"
#include "api/problem.hpp"
#include "sim/robot_system.hpp"
#include "sim/run_result.hpp"
#include "sim/run_spec.hpp"

namespace eelab::api {

// One field of a robot's request sections as the dashboard shows it (GET /api/v1/robots).
struct RobotField {
  std::string path{};            // dotted request path, as in problem+json errors: "gait.alpha_deg"
  std::string key{};             // short name (form control ids, sweep axes): "alpha"
  std::string label{};           // "α amplitude"
  std::string unit{};            // "deg" ("" when dimensionless)
  std::string type{};            // "number" | "integer" | "choice" | "list" | "vector" | "matrix"
  std::optional<Range> range{};  // limits (of each element for list/vector)
  std::vector<std::pair<std::string, std::string>> choices{};  // choice: value, label
  std::vector<std::pair<std::string, std::string>> parts{};    // vector: each element's label and unit
  std::string legend{};                                        // vector: the group's heading
  std::optional<std::pair<std::string, std::string>> when{};   // present only when path == value
  // list: its length is the value at `path` + offset; the form fills a new list with `fill`.
  struct LengthFrom {
    std::string path;
    int offset;
    double fill;
  };
  std::optional<LengthFrom> length_from{};
  bool form = true;  // on the new-run form (else advanced)
  // What the dashboard's other views need (web/js/robots.js); null when the field has none, and
  // for a vector an array with one entry per element (null where none):
  //   symbol  the short name of plots, legends and the event log: "α"
  //   sweep   the values a new sweep axis over it starts with: {from, to, count} or {list}, and
  //           first: true on the axes a new sweep form starts with (null: not a sweep axis)
  //   base    a base field of the sweep form: true, or {choices} to offer only some values
  //   live    its slider in the live view, for a field a running session's PATCH /inputs takes:
  //           {min, max, step, id, blend_s (optional), label (when not the field's)}
  nlohmann::json symbol{}, sweep{}, base{}, live{};
  std::string axis{};  // the sweep axis's short name when not `path` ("links")
};

// The dashboard hints of a RobotField, as the descriptors write them.
nlohmann::json sweep_range(double from, double to, int count, bool first = false);  // {from, to, count[, first]}
nlohmann::json sweep_list(const std::string& values);                               // {list: "5, 10, 20"}
// {min, max, step, id[, blend_s][, label]}; blend_s < 0: none.
nlohmann::json slider(double min, double max, double step, const std::string& id, double blend_s = -1,
                      const std::string& label = "");

struct RobotDescriptor {
  RobotKind kind;
  std::string title;                  // "Snake robot (n-link, swimming)"
  std::vector<std::string> sections;  // the request sections it owns, e.g. {"snake", "gait"}
  // The stop section's choices and defaults for this robot.
  std::vector<std::string> metrics;
  std::string default_metric;
  double default_max_time_s;
  // The store's summary columns (db/summary.hpp) its normalized requests fill.
  std::vector<std::string> summary_columns;
  // The keys its live state frames carry besides seq, t, wall_ms, distance_m, speed_m_s,
  // power_w and energy_j (docs/streaming.md), each with the stream's field group that selects it
  // ("pose", "links" or "joints" of ?fields=), and the keys its hello frame adds.
  std::vector<std::pair<std::string, std::string>> frame_keys;
  std::vector<std::string> hello_keys;
  std::vector<RobotField> fields;

  // Reads this robot's sections of a request into spec (top: the request's reader).
  void (*read)(FieldReader& top, RunSpec& spec, std::vector<FieldError>& errors);
  // Writes this robot's sections of the normalized request.
  void (*write)(const RunSpec& spec, nlohmann::json& request);
  // The drive of a run before any input change (its gait, its thrust...), as an InputEvent.
  InputEvent (*initial_drive)(const RunSpec& spec);
  // Reads one input change (an entry of "events" when live is false, a live session's PATCH body
  // when true) over the current drive; r is the change's reader at `path` ("" for a body).
  InputEvent (*read_change)(FieldReader& r, const std::string& path, const RunSpec& spec, const InputEvent& drive,
                            bool live, std::vector<FieldError>& errors);
  // Writes the drive of an input change into its JSON object (an event of the request or the stream).
  void (*write_change)(const InputEvent& event, nlohmann::json& out);
  // Writes this robot's fields of the result document ("final", per-joint or per-DOF energy...).
  void (*write_result)(const RunResult& result, nlohmann::json& out);
  // Writes this robot's fields of a live state frame from the system's state x.
  void (*write_frame)(const RobotSystem& system, const Sample& sample, const double* x, nlohmann::json& frame);
  // Writes this robot's fields of the stream's hello frame.
  void (*write_hello)(const RunSpec& spec, nlohmann::json& hello);
  // The paper's set-up of this robot as a normalized request (GET /api/v1/presets).
  nlohmann::json (*preset)();

  const char* name() const;  // the sim/ robot type's name
};

// Every descriptor, in registration order (the first is the default robot of a request).
const std::vector<const RobotDescriptor*>& robots();
const RobotDescriptor& robot(RobotKind kind);
const RobotDescriptor* find_robot(std::string_view name);  // null when unknown
std::vector<std::string> robot_names();

// GET /api/v1/robots: {"robots": [{name, title, sections, metrics, summary_columns, frame_keys,
// hello_keys, fields: [{path, key, label, unit, type, default, minimum, maximum, ...}]}]}.
nlohmann::json robots_json();

// The descriptors (each defined in its api/<robot>_robot.cpp).
const RobotDescriptor& snake_robot();
const RobotDescriptor& rov_robot();

}  // namespace eelab::api
