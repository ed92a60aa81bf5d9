// The robot registry (sim/robot_registry.hpp, api/robot_registry.hpp), every registered robot end
// to end: its preset parsed, run as a live session whose frames are collected (the stream), its
// result stored in a real SQLite file and read back (the store's summary columns), and its entry
// of GET /api/v1/robots checked against the request parser. A robot added to the registry is
// tested here without a new test.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <cstdio>
#include <filesystem>
#include <set>
#include <unistd.h>

#include "api/field_path.hpp"
#include "api/robot_registry.hpp"
#include "api/run_request_json.hpp"
#include "api/run_result_json.hpp"
#include "api/version.hpp"
#include "db/open_store.hpp"
#include "server/live_session.hpp"
#include "sim/robot_registry.hpp"

using namespace eelab;
using nlohmann::json;

namespace {

// Every frame a subscriber is given, parsed back (JSON encoding, all fields).
class Collector : public server::Subscriber {
 public:
  void deliver(std::shared_ptr<const std::string> bytes, bool, server::FrameKind kind) override {
    frames.push_back({kind, json::parse(*bytes)});
  }
  std::vector<std::pair<server::FrameKind, json>> frames;
};

// A summary column of the store by its name (db/records.hpp), as JSON (null when NULL).
json column(const db::RunSummary& s, const std::string& name) {
  auto j = [](const auto& v) { return v ? json(*v) : json(nullptr); };
  if (name == "links") return j(s.links);
  if (name == "pattern") return j(s.pattern);
  if (name == "alpha_deg") return j(s.alpha_deg);
  if (name == "omega_deg_s") return j(s.omega_deg_s);
  if (name == "delta_deg") return j(s.delta_deg);
  if (name == "gamma_deg") return j(s.gamma_deg);
  if (name == "tau_x_n") return j(s.tau_x_n);
  ADD_FAILURE() << "a summary column the test does not know: " << name;
  return nullptr;
}

// Where each request-side summary column comes from in a normalized request (db/summary.hpp).
const std::map<std::string, std::string> kColumnPath = {
    {"links", "/snake/links"},        {"pattern", "/gait/pattern"},
    {"alpha_deg", "/gait/alpha_deg"}, {"omega_deg_s", "/gait/omega_deg_s"},
    {"delta_deg", "/gait/delta_deg"}, {"gamma_deg", "/gait/gamma_deg"},
    {"tau_x_n", "/thrust/tau/0"}};

// The preset of a robot made short: 0.1 m (at the snake's ~0.06 m/s or the ROV's 2 m/s rise) and
// 20 samples a second.
json short_request(const api::RobotDescriptor& robot) {
  json req = robot.preset();
  req["stop"]["distance_m"] = 0.1;
  req["output"]["rate_hz"] = 20.0;
  return req;
}

class TempDir {
 public:
  TempDir() : path_(std::filesystem::temp_directory_path() / ("eelab-registry-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace

TEST(RobotRegistry, EveryRobotKindHasOneTypeAndOneDescriptorUnderOneName) {
  const auto& types = robot_types();
  const auto& robots = api::robots();
  ASSERT_EQ(types.size(), robots.size());
  ASSERT_GE(robots.size(), 2u);  // snake and ROV (model-notes §1, §2)
  std::set<std::string> names, sections;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    EXPECT_EQ(robots[i]->kind, types[i].kind) << "api/robot_registry.cpp lists the robots in sim's order";
    EXPECT_STREQ(robots[i]->name(), types[i].name);
    EXPECT_STREQ(to_string(types[i].kind), types[i].name);
    EXPECT_EQ(find_robot_type(types[i].name), &types[i]);
    EXPECT_EQ(api::find_robot(types[i].name), robots[i]);
    EXPECT_TRUE(names.insert(types[i].name).second) << "two robots named " << types[i].name;
    for (const auto& s : robots[i]->sections)
      EXPECT_TRUE(sections.insert(s).second) << "section " << s << " owned twice";
  }
  EXPECT_EQ(find_robot_type("submarine"), nullptr);
  EXPECT_EQ(api::find_robot("submarine"), nullptr);
}

// Each type's state_size (the sweep engine's order) is its system's, without building it: the
// presets, and the snake at the ends of its range of links.
TEST(RobotRegistry, StateSizeIsTheSystems) {
  for (const api::RobotDescriptor* robot : api::robots()) {
    SCOPED_TRACE(robot->name());
    const RunSpec spec = api::parse_run_request(robot->preset());
    const RobotType& type = robot_type(spec.robot);
    EXPECT_EQ(type.state_size(spec), type.make_system(spec)->state_size());
  }
  for (int links : {2, 10, 200}) {
    RunSpec spec = api::parse_run_request(api::find_robot("snake")->preset());
    spec.snake.params.links = links;
    const RobotType& type = robot_type(RobotKind::snake);
    EXPECT_EQ(type.state_size(spec), type.make_system(spec)->state_size()) << links << " links";
  }
}

// Each robot: parse → simulate (a live session) → stream → store → summary.
TEST(RobotRegistry, EachRobotEndToEnd) {
  TempDir dir;
  auto store = db::open_store(dir.file("runs.db"));
  for (const api::RobotDescriptor* robot : api::robots()) {
    SCOPED_TRACE(robot->name());
    // Parse: the preset is a normalized request, so reading and writing it gives it back.
    const json preset = robot->preset();
    const RunSpec preset_spec = api::parse_run_request(preset);
    EXPECT_EQ(preset_spec.robot, robot->kind);
    EXPECT_EQ(api::normalized_request(preset_spec), preset);
    // A section of another robot is refused, naming it.
    for (const api::RobotDescriptor* other : api::robots()) {
      if (other == robot) continue;
      json bad = preset;
      bad[other->sections.front()] = json::object();
      try {
        api::parse_run_request(bad);
        ADD_FAILURE() << "a " << other->sections.front() << " section was taken";
      } catch (const api::ProblemError& e) {
        EXPECT_NE(e.problem().to_json().dump().find("\"field\":\"" + other->sections.front() + "\""),
                  std::string::npos);
      }
    }

    const json request = short_request(*robot);
    const RunSpec spec = api::parse_run_request(request);
    const json normalized = api::normalized_request(spec);

    // Simulate as a live session, with a subscriber from the start (one io thread: the order of
    // posts is the order of delivery).
    boost::asio::io_context io;
    auto collector = std::make_shared<Collector>();
    std::optional<RunResult> result;
    std::optional<RunSpec> recorded;
    auto session = std::make_shared<server::LiveSession>(
        io, "r-" + std::string(robot->name()), spec, server::SessionLimits{},
        [&](const std::string&, const RunSpec& s, const RunResult& r) {
          recorded = s;
          result = r;
        },
        [] {});
    session->subscribe(collector);
    session->start();
    io.run();
    ASSERT_TRUE(result.has_value());
    EXPECT_EQ(result->status, RunStatus::completed) << result->message;
    EXPECT_TRUE(result->reached);
    EXPECT_GE(result->distance_m, 0.1 - 1e-9);  // the stop distance, located by root finding

    // Stream: hello first with the robot's hello keys, then state frames with its frame keys and
    // none of another robot's, and a summary last.
    const auto& frames = collector->frames;
    ASSERT_GE(frames.size(), 3u);
    ASSERT_EQ(frames.front().first, server::FrameKind::hello);
    EXPECT_EQ(frames.front().second["robot"], robot->name());
    for (const auto& k : robot->hello_keys) EXPECT_TRUE(frames.front().second.contains(k)) << "hello lacks " << k;
    EXPECT_EQ(frames.back().first, server::FrameKind::summary);
    std::set<std::string> foreign;
    for (const api::RobotDescriptor* other : api::robots())
      if (other != robot)
        for (const auto& [key, group] : other->frame_keys) foreign.insert(key);
    for (const auto& [key, group] : robot->frame_keys) foreign.erase(key);
    int states = 0;
    for (const auto& [kind, f] : frames) {
      if (kind != server::FrameKind::state) continue;
      ++states;
      for (const auto& [key, group] : robot->frame_keys) {
        EXPECT_TRUE(f.contains(key)) << "frame lacks " << key;
        // The key's field group selects it: without that group the frame has no such key.
        const unsigned bit = group == "pose" ? server::kPose : group == "links" ? server::kLinks : server::kJoints;
        EXPECT_TRUE(group == "pose" || group == "links" || group == "joints") << group;
        const json filtered = json::parse(*server::encode_frame(f, server::kAllFields & ~bit, false));
        EXPECT_FALSE(filtered.contains(key)) << key << " survives without field group " << group;
      }
      for (const auto& key : foreign) EXPECT_FALSE(f.contains(key)) << "frame has another robot's " << key;
    }
    // 20 Hz over the run's time, the first sample at t = 0 (± the last, at the stop event).
    EXPECT_NEAR(states, std::floor(result->time_s * 20.0) + 1, 1.0);
    EXPECT_EQ(frames.back().second["result"], api::result_json(*recorded, *result));

    // Store, as the server records a run (server/run_service.cpp), then read back.
    db::NewRun nr;
    nr.request_json = request.dump();
    nr.normalized_request_json = normalized.dump();
    nr.request_hash = api::request_hash(spec);
    nr.version = "test";
    const db::RunRecord created = store->submit_run(nr).get();
    EXPECT_EQ(created.robot, robot->name());
    db::FinishRun fin;
    fin.status = db::RunState::completed;
    fin.result_json = api::result_json(*recorded, *result).dump();
    fin.samples = db::SampleTable{api::sample_columns(), api::sample_values(result->samples)};
    store->finish_run(created.id, fin).get();
    const auto back = store->get_run(created.id);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(json::parse(back->normalized_request_json), normalized);

    // Summary: the robot's columns hold the request's values, every other request column is NULL.
    std::set<std::string> mine(robot->summary_columns.begin(), robot->summary_columns.end());
    for (const auto& [name, path] : kColumnPath) {
      const json v = column(back->summary, name);
      if (mine.count(name)) EXPECT_EQ(v, normalized.at(json::json_pointer(path))) << name;
      else EXPECT_TRUE(v.is_null()) << name << " is set for a " << robot->name() << " run";
    }
    for (const auto& name : mine) EXPECT_TRUE(kColumnPath.count(name)) << "an unknown summary column " << name;
    ASSERT_TRUE(back->summary.distance_m && back->summary.energy_j);
    EXPECT_EQ(*back->summary.distance_m, result->distance_m);
    EXPECT_EQ(*back->summary.energy_j, result->energy_j);
  }
}

// GET /api/v1/robots against the parser: every field's default is the preset's value, and a value
// past a field's limit is refused by the parser naming that field.
TEST(RobotRegistry, TheDashboardFieldsAreThoseTheParserChecks) {
  const json doc = api::robots_json();
  for (const json& r : doc.at("robots")) {
    SCOPED_TRACE(r.at("name").get<std::string>());
    const api::RobotDescriptor* robot = api::find_robot(r.at("name").get<std::string>());
    ASSERT_NE(robot, nullptr);
    const json preset = robot->preset();
    EXPECT_EQ(r.at("fields").size(), robot->fields.size());
    for (const json& f : r.at("fields")) {
      const std::string path = f.at("path");
      SCOPED_TRACE(path);
      const auto ptr = api::field_pointer(path);
      if (!f.contains("when")) {
        ASSERT_TRUE(preset.contains(ptr));
        EXPECT_EQ(f.at("default"), preset.at(ptr));
      }
      if (!f.contains("maximum") || f.at("maximum").is_null() || f.contains("when")) continue;
      const double over = f.at("maximum").get<double>() + 1.0;
      json bad = preset;
      const bool array = f.at("type") == "vector";
      bad[array ? api::field_pointer(path + "[0]") : ptr] =
          f.at("type") == "integer" ? json(static_cast<long>(over)) : json(over);
      try {
        api::parse_run_request(bad);
        ADD_FAILURE() << "a value over the maximum was taken";
      } catch (const api::ProblemError& e) {
        const std::string text = e.problem().to_json().dump();
        EXPECT_NE(text.find("\"field\":\"" + (array ? path + "[0]" : path) + "\""), std::string::npos) << text;
      }
    }
  }
}
