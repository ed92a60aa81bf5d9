#pragma once
// What a store tells its subscribers (Store::subscribe): a run's or a sweep's status (or a
// sweep's counts) changed, committed. SQLite delivers them in-process after each commit;
// PostgreSQL through LISTEN/NOTIFY (every writer's transaction notifies, triggers of schema
// step 4), so a front end hears of its workers' runs and several servers of each other's.
// A subscriber is called on the store's thread (the SQLite writer, the PostgreSQL listener): it
// must return quickly and never call back into the store.
// `resync`: events may have been missed (the listen connection was lost and is back): whoever
// waits for a change reads the store again.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace eelab::db {

struct StoreEvent {
  enum class Kind { run, sweep, resync };
  Kind kind = Kind::run;
  std::string id;      // the run's or sweep's id (empty for resync)
  std::string status;  // its status after the change ("queued", "running", "completed", ...)
};

// The payload text of a NOTIFY ({"kind":"run","id":"…","status":"…"}) and back; nullopt for
// text that is not one.
std::string event_payload(const StoreEvent& e);
std::optional<StoreEvent> parse_event_payload(const std::string& text);

using StoreListener = std::function<void(const StoreEvent&)>;

// Subscribers and their fan-out (thread-safe). A subscription lasts as long as its token.
class EventHub {
 public:
  std::shared_ptr<void> subscribe(StoreListener listener);
  void publish(const StoreEvent& e) const;
  bool empty() const;

 private:
  struct Entry {
    std::uint64_t key;
    std::shared_ptr<StoreListener> fn;
  };
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
  std::uint64_t next_ = 0;
  std::shared_ptr<EventHub*> self_ = std::make_shared<EventHub*>(this);  // tokens outliving the hub do nothing
  void remove(std::uint64_t key);
};

}  // namespace eelab::db
