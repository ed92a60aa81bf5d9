#pragma once
// Waits, for the streams, on runs that this process does not run: a front end's runs that
// `eelab worker` processes claim, another server's runs in a shared store. The store's events
// (db::Store::subscribe: in-process on SQLite, LISTEN/NOTIFY on PostgreSQL) wake it at once; a
// slow poll (every `poll_interval`, --event-poll-ms) reads the watched runs again in case an
// event was missed, and so does a `resync` event (the listen connection came back). It reads
// the store on a thread of its own, never on an io thread, and calls the watchers there.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "db/store.hpp"

namespace eelab::server {

class RunWatch {
 public:
  // Called on the watch thread with the run as read after each change of its status.
  using Callback = std::function<void(const db::RunRecord&)>;

  RunWatch(db::Store& store, std::chrono::milliseconds poll_interval);
  ~RunWatch();
  RunWatch(const RunWatch&) = delete;
  RunWatch& operator=(const RunWatch&) = delete;

  // Calls `callback` whenever run `id`'s status differs from the last one seen (`known` first),
  // until it is terminal or the returned token is dropped.
  std::shared_ptr<void> watch(const std::string& id, db::RunState known, Callback callback);

  std::uint64_t events() const;  // store events heard (for /metrics)
  std::size_t watched() const;

 private:
  struct Watcher {
    std::string id;
    db::RunState last;
    std::shared_ptr<Callback> callback;
  };
  void loop();
  void check(const std::set<std::string>& ids);

  db::Store& store_;
  std::chrono::milliseconds poll_interval_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::uint64_t, Watcher> watchers_;
  std::set<std::string> changed_;  // ids named by events since the last check
  bool resync_ = false, stopping_ = false;
  std::uint64_t next_key_ = 0, events_ = 0;
  std::shared_ptr<void> subscription_;
  std::shared_ptr<RunWatch*> self_ = std::make_shared<RunWatch*>(this);  // tokens outliving the watch do nothing
  std::thread thread_;
};

}  // namespace eelab::server
