#include "db/internal/postgres_listener.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <pqxx/pqxx>

namespace eelab::db::detail::pg {

namespace {

constexpr const char* kChannel = "eelab_events";

class Receiver final : public pqxx::notification_receiver {
 public:
  Receiver(pqxx::connection_base& c, EventHub& hub) : pqxx::notification_receiver(c, kChannel), hub_(hub) {}
  void operator()(const std::string& payload, int /*backend_pid*/) override {
    if (auto e = parse_event_payload(payload)) hub_.publish(*e);
  }

 private:
  EventHub& hub_;
};

// The URL with application_name=eelab-listen (so that it can be told apart in pg_stat_activity).
std::string listen_url(const std::string& url) {
  return url + (url.find('?') == std::string::npos ? "?" : "&") + "application_name=eelab-listen";
}

}  // namespace

Listener::Listener(std::string url, EventHub& hub) : url_(listen_url(url)), hub_(hub) {
  if (::pipe(wake_) != 0) throw std::runtime_error("pipe() failed for the PostgreSQL listener");
  thread_ = std::thread([this] { loop(); });
}

Listener::~Listener() {
  stopping_ = true;
  const char b = 1;
  [[maybe_unused]] const auto n = ::write(wake_[1], &b, 1);
  if (thread_.joinable()) thread_.join();
  ::close(wake_[0]);
  ::close(wake_[1]);
}

void Listener::loop() {
  using namespace std::chrono_literals;
  std::chrono::milliseconds backoff = 100ms;
  bool first = true;
  // Waits `ms` on the wake-up pipe; false when stopping.
  auto pause = [this](std::chrono::milliseconds ms) {
    pollfd p{wake_[0], POLLIN, 0};
    ::poll(&p, 1, static_cast<int>(ms.count()));
    return !stopping_;
  };
  while (!stopping_) {
    try {
      pqxx::connection conn(url_);
      Receiver receiver(conn, hub_);  // LISTEN eelab_events
      conn.get_notifs();
      if (!first) {
        ++reconnects_;
        std::cerr << "eelab: store events: the listen connection is back; reading the store again\n";
        hub_.publish(StoreEvent{StoreEvent::Kind::resync, "", ""});
      }
      first = false;
      backoff = 100ms;
      while (!stopping_) {
        pollfd fds[2] = {{conn.sock(), POLLIN, 0}, {wake_[0], POLLIN, 0}};
        if (::poll(fds, 2, 30'000) < 0) continue;
        if (stopping_) return;
        conn.get_notifs();  // throws broken_connection when the server has gone
        if (!conn.is_open()) throw pqxx::broken_connection("the listen connection closed");
      }
    } catch (const std::exception& e) {
      if (stopping_) return;
      std::cerr << "eelab: store events: the listen connection failed (" << e.what() << "); again in "
                << backoff.count() << " ms\n";
      first = false;  // the next successful connection is a reconnection
      if (!pause(backoff)) return;
      backoff = std::min<std::chrono::milliseconds>(backoff * 2, 5s);
    }
  }
}

}  // namespace eelab::db::detail::pg
