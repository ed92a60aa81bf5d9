#pragma once
// Helpers of the run store tests: a temporary directory under /tmp, documents shaped like the
// real request/result documents, file hashing.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "db/sqlite_store.hpp"

namespace eelab::db::test {

class TempDir {
 public:
  TempDir() {
    std::string tmpl = "/tmp/eelab_db_test_XXXXXX";
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    dir_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline nlohmann::json snake_request(std::int64_t links = 10, const std::string& pattern = "lateral", double alpha = 30,
                                    double omega = 120, double delta = 40, double gamma = 0,
                                    const std::string& method = "bdf", double rtol = 1e-8) {
  return {{"robot", "snake"},
          {"snake", {{"links", links}, {"link_length_m", 0.28}, {"kp", 200.0}}},
          {"gait",
           {{"pattern", pattern},
            {"alpha_deg", alpha},
            {"omega_deg_s", omega},
            {"delta_deg", delta},
            {"gamma_deg", gamma}}},
          {"solver", {{"method", method}, {"rtol", rtol}, {"atol", 1e-8}}},
          {"stop", {{"distance_m", 4.0}, {"metric", "euclidean"}, {"max_time_s", 1000.0}}},
          {"output", {{"rate_hz", 50.0}}}};
}

inline nlohmann::json rov_request(double tau_x = 2000, const std::string& method = "bdf", double rtol = 1e-8) {
  return {{"robot", "rov"},
          {"thrust", {{"tau", {tau_x, 0.0, 0.0, 0.0, 0.0, 0.0}}}},
          {"solver", {{"method", method}, {"rtol", rtol}, {"atol", 1e-8}}},
          {"stop", {{"distance_m", 4.0}, {"metric", "rise"}, {"max_time_s", 600.0}}}};
}

inline nlohmann::json result_doc(double distance, double time, double energy, std::optional<double> cot, double power,
                                 double speed, double residual, const std::string& status = "completed") {
  nlohmann::json j = {{"status", status},
                      {"distance_m", distance},
                      {"time_s", time},
                      {"energy_j", energy},
                      {"mean_power_w", power},
                      {"mean_speed_m_s", speed},
                      {"energy_balance_residual", residual},
                      {"message", "distance reached"},
                      {"version", {{"release", "0.1.0"}, {"commit", "test"}}}};
  if (cot) j["cot"] = *cot;
  return j;
}

inline NewRun new_run(const nlohmann::json& normalized, std::vector<std::string> tags = {}, std::string note = "") {
  NewRun r;
  r.request_json = normalized.dump();
  r.normalized_request_json = normalized.dump();
  r.request_hash = "0123456789abcdef";
  r.version = "0.1.0+test";
  r.tags = std::move(tags);
  r.note = std::move(note);
  return r;
}

// Fast options for tests that write a lot (durability is tested separately).
inline StoreOptions fast_options() {
  StoreOptions o;
  o.durability = Durability::normal;
  return o;
}

inline void expect_integrity(const SqliteStore& store) {
  std::vector<std::string> problems;
  EXPECT_TRUE(store.integrity_check(&problems)) << (problems.empty() ? "" : problems.front());
}

}  // namespace eelab::db::test
