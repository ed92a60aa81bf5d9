#include "db/store_events.hpp"

#include <nlohmann/json.hpp>

namespace eelab::db {

namespace {
const char* kind_name(StoreEvent::Kind k) {
  switch (k) {
    case StoreEvent::Kind::run: return "run";
    case StoreEvent::Kind::sweep: return "sweep";
    case StoreEvent::Kind::resync: return "resync";
  }
  return "run";
}
}  // namespace

std::string event_payload(const StoreEvent& e) {
  return nlohmann::json{{"kind", kind_name(e.kind)}, {"id", e.id}, {"status", e.status}}.dump();
}

std::optional<StoreEvent> parse_event_payload(const std::string& text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) return std::nullopt;
  auto str = [&](const char* k) -> std::optional<std::string> {
    auto it = j.find(k);
    if (it == j.end() || !it->is_string()) return std::nullopt;
    return it->get<std::string>();
  };
  const auto kind = str("kind"), id = str("id"), status = str("status");
  if (!kind || !id || !status) return std::nullopt;
  StoreEvent e;
  if (*kind == "run") e.kind = StoreEvent::Kind::run;
  else if (*kind == "sweep") e.kind = StoreEvent::Kind::sweep;
  else return std::nullopt;
  e.id = *id;
  e.status = *status;
  return e;
}

std::shared_ptr<void> EventHub::subscribe(StoreListener listener) {
  std::lock_guard lock(mutex_);
  const std::uint64_t key = next_++;
  entries_.push_back({key, std::make_shared<StoreListener>(std::move(listener))});
  std::weak_ptr<EventHub*> weak = self_;
  return std::shared_ptr<void>(nullptr, [weak, key](void*) {
    if (auto self = weak.lock()) (*self)->remove(key);
  });
}

void EventHub::remove(std::uint64_t key) {
  std::lock_guard lock(mutex_);
  std::erase_if(entries_, [key](const Entry& e) { return e.key == key; });
}

void EventHub::publish(const StoreEvent& e) const {
  std::vector<std::shared_ptr<StoreListener>> fns;
  {
    std::lock_guard lock(mutex_);
    for (const auto& entry : entries_) fns.push_back(entry.fn);
  }
  for (const auto& fn : fns) (*fn)(e);
}

bool EventHub::empty() const {
  std::lock_guard lock(mutex_);
  return entries_.empty();
}

}  // namespace eelab::db
