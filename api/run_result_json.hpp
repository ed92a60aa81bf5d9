#pragma once
// The run result, version 1, as JSON; and the sampled time series as CSV.

#include <nlohmann/json.hpp>
#include <ostream>

#include "sim/run_result.hpp"
#include "sim/run_spec.hpp"

namespace eelab::api {

// Everything but the wall time, so that the same request gives the same document.
nlohmann::json result_json(const RunSpec& spec, const RunResult& result);

// The time series as a table: columns t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg,speed_m_s,
// power_w,energy_j,distance_m and the values row-major (angles converted to degrees).
const std::vector<std::string>& sample_columns();
std::vector<double> sample_values(const std::vector<Sample>& samples);
// CSV with one header row; `every` keeps every N-th row and always the last one.
void write_table_csv(std::ostream& out, const std::vector<std::string>& columns, const std::vector<double>& values,
                     std::size_t every = 1);
// The same in parts: the header row, then the kept rows among rows [first, last) of the table
// (`every` counts from row 0 and the table's last row is always kept).
void write_table_csv_header(std::ostream& out, const std::vector<std::string>& columns);
void write_table_csv_rows(std::ostream& out, std::size_t columns, const std::vector<double>& values, std::size_t every,
                          std::size_t first, std::size_t last);
void write_samples_csv(std::ostream& out, const std::vector<Sample>& samples);

}  // namespace eelab::api
