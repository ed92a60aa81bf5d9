#pragma once
// The frames of a run's stream (docs/streaming.md) as bytes: the field groups a subscriber asks
// for, its stream options, and the encoding of one frame (JSON text or MessagePack) with the
// groups it did not ask for left out. server/live_session.cpp encodes each frame once per
// (fields, encoding) and shares the bytes between its subscribers.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace eelab::server {

enum class FrameKind { hello, state, event, summary, lag };

// Field groups of a state frame (seq, t and distance_m are always present).
enum StreamField : unsigned {
  kPose = 1,
  kLinks = 2,
  kJoints = 4,
  kSpeed = 8,
  kPower = 16,
  kEnergy = 32,
  kAllFields = 63
};

struct StreamOptions {
  double rate_hz = 30;  // 1..240
  unsigned fields = kAllFields;
  bool msgpack = false;
  std::optional<long> since;  // resume after this state seq
};

std::shared_ptr<const std::string> encode_frame(const nlohmann::json& frame, unsigned fields, bool msgpack);

}  // namespace eelab::server
