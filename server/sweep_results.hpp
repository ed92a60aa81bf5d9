#pragma once
// GET /api/v1/sweeps/{id}/results: a sweep's stored runs put back on its grid. The runs carry
// no grid position, so each is matched to its point by request hash (the hash covers the whole
// normalized request, so a run matches exactly the points that would produce it; points with
// the same request take one run each, in grid order). Points without a finished run are left
// out; runs that match no point (another version's grid) are ignored, and so are cancelled
// runs (a sweep stores only runs that ended; a cancelled one was cut off by a crash between
// its two writes, and resuming the sweep runs its point again).
//
//   {"axes": [{"path": "links", "values": [5, 10]}, ...],   labels in first-seen order
//    "rows": [{"index": 0, "point": {"links": 5, ...}, "run_id": "...", "status": "completed",
//              "message": "...", "time_s": ..., "distance_m": ..., "energy_j": ..., "cot": ...,
//              "mean_power_w": ..., "mean_speed_m_s": ..., "energy_balance_residual": ...}]}

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "db/records.hpp"
#include "sweep/grid.hpp"

namespace eelab::server {

bool has_outcome(db::RunState state);  // completed, time_limit, diverged or failed
nlohmann::json sweep_results_json(const std::vector<sweep::Point>& points, const std::vector<db::RunRecord>& runs);

// The same rows as CSV: index, one column per axis, run_id, status, message, then the numbers
// (shortest text that reads back to the same double; empty for null and for an axis a point
// does not have).
std::string sweep_results_csv(const nlohmann::json& results);

}  // namespace eelab::server
