#pragma once
// Small codecs of the store: base64url (cursors), time-ordered ids, packed doubles (samples).

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace eelab::db::detail {

std::string base64url_encode(std::string_view bytes);                // no padding
std::optional<std::string> base64url_decode(std::string_view text);  // nullopt if malformed

// 26 characters of Crockford base32: 48 bits of Unix milliseconds, then 80 random bits.
// Ids from one generator sort (as text) in the order they were made, even within a
// millisecond or when the clock steps back (the random part is then incremented).
class IdGenerator {
 public:
  IdGenerator();
  std::string next(std::chrono::system_clock::time_point now = std::chrono::system_clock::now());

 private:
  std::mutex mutex_;
  std::mt19937_64 rng_;
  std::uint64_t last_ms_ = 0;
  std::uint64_t hi_ = 0;  // upper 16 of the 80 random bits
  std::uint64_t lo_ = 0;  // lower 64
};

// Doubles as little-endian IEEE 754 binary64, 8 bytes each, bit-exact.
std::vector<unsigned char> pack_doubles(const std::vector<double>& values);
std::vector<double> unpack_doubles(const unsigned char* data, std::size_t size);  // size % 8 == 0

}  // namespace eelab::db::detail
