#pragma once
// What the PostgreSQL store's writes share (db/postgres_store.cpp, postgres_store_sweeps.cpp,
// postgres_job_queue.cpp): the NUL check PostgreSQL's text needs, and futures of work done in
// the caller's thread. Internal to db/.

#include <future>
#include <string>
#include <type_traits>
#include <utility>

#include "db/errors.hpp"

namespace eelab::db::detail::pg {

// PostgreSQL text cannot hold NUL characters; SQLite's can. Refused here as bad input.
inline void check_no_nul(const std::string& field, const std::string& value) {
  if (value.find('\0') != std::string::npos) throw ValidationError(field, "", "no NUL characters (U+0000)");
}

inline std::future<void> ready_void() {
  std::promise<void> p;
  p.set_value();
  return p.get_future();
}
template <class T, class F>
std::future<T> as_future(F fn) {
  std::promise<T> p;
  try {
    if constexpr (std::is_void_v<T>) {
      fn();
      p.set_value();
    } else {
      p.set_value(fn());
    }
  } catch (...) {
    p.set_exception(std::current_exception());
  }
  return p.get_future();
}

}  // namespace eelab::db::detail::pg
