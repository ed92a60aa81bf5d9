#pragma once
// The LISTEN side of PostgreSQL's store events (db/store_events.hpp): one dedicated connection
// (application_name eelab-listen) on a thread of its own that LISTENs on eelab_events and hands
// each notification, parsed, to the hub. Every writer's transaction notifies through triggers
// (schema step 4, db/internal/postgres_schema.cpp), delivered when it commits. When the
// connection is lost (a restart, pg_terminate_backend) the thread reconnects with backoff
// (100 ms doubling to 5 s) and then publishes a `resync` event: what changed meanwhile was not
// heard, and whoever waits reads the store again. Internal to db/ (includes libpqxx).

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "db/store_events.hpp"

namespace eelab::db::detail::pg {

class Listener {
 public:
  Listener(std::string url, EventHub& hub);
  ~Listener();  // stops and joins the thread at once (a wake-up pipe, not a timeout)
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  std::uint64_t reconnects() const { return reconnects_.load(); }

 private:
  void loop();
  std::string url_;
  EventHub& hub_;
  int wake_[2] = {-1, -1};
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> reconnects_{0};
  std::thread thread_;
};

}  // namespace eelab::db::detail::pg
