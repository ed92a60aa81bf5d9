#pragma once
// One client message on a run's stream (docs/streaming.md): {"auth": token},
// {"action": "pause"|"resume"|"stop"|"rate", ...} or {"inputs": {...}}. Replies — errors, the
// control answer, the auth verdict — go through `reply` as JSON text, perhaps later from the
// session's strand. Apart from the socket this is all a message does, so the fuzzer
// (tests/fuzz/ws_message_fuzz.cpp) runs exactly the server's code.
#include <functional>
#include <memory>
#include <string>

#include "server/live_session.hpp"
#include "server/server_config.hpp"

namespace eelab::server {

struct StreamClient {
  bool write_authorised = false;  // may send control messages (set by the upgrade or {"auth"})
};

// `session` is null when the run is not running. Never throws for any `text`.
void handle_stream_message(const ServerConfig& config, const std::shared_ptr<LiveSession>& session,
                           StreamClient& client, const std::string& text,
                           const std::function<void(std::string)>& reply);

}  // namespace eelab::server
