#pragma once
// The one-process lock of the SQLite store (StoreOptions::exclusive): an exclusive flock() on
// the side file "<path>.lock", taken before the database file is opened and held by the returned
// descriptor until it is closed or the process dies. A second open while it is held fails with
// OpenError(locked) naming the holder's pid.

#include <string>

namespace eelab::db::detail {

// Returns the descriptor holding the lock; throws OpenError (locked, or io).
int lock_store(const std::string& path);

}  // namespace eelab::db::detail
