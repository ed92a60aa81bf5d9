#include "sim/run_result.hpp"

namespace eelab {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::completed: return "completed";
    case RunStatus::time_limit: return "time_limit";
    case RunStatus::diverged: return "diverged";
    case RunStatus::cancelled: return "cancelled";
  }
  return "?";
}

}  // namespace eelab
