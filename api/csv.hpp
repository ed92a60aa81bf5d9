#pragma once
// The one CSV writer of eelab (RFC 4180): the sweep rows (sweep/row_io), the run export
// (server/run_export) and the sampled time series (api/run_result_json) quote through it.
#include <string>
#include <string_view>
#include <vector>

namespace eelab::api {

// One field: quoted ("" for a quote inside) when it holds a comma, quote, CR or LF, or starts
// or ends with a space (which readers that trim would otherwise lose); else as it is.
std::string csv_field(std::string_view text);
// The fields joined by commas, ended by "\n".
std::string csv_record(const std::vector<std::string>& fields);

}  // namespace eelab::api
