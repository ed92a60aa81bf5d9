// libFuzzer target: the run store's codecs (db/internal/codec.*, the list cursor of
// db/internal/query_plan.*). base64url decode/encode round-trip exactly, packed doubles
// round-trip bit-exactly, and a fuzzed cursor is either refused with a QueryError or decodes
// to a cursor that encodes back to an equivalent one.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "db/errors.hpp"
#include "db/internal/codec.hpp"
#include "db/internal/query_plan.hpp"
#include "fuzz_util.hpp"

using namespace eelab;
using namespace eelab::db::detail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);

  // base64url: encode(bytes) decodes to bytes; a text that decodes re-encodes to itself.
  const std::string enc = base64url_encode(bytes);
  const auto dec = base64url_decode(enc);
  if (!dec || *dec != bytes) fuzz::finding("base64url does not round-trip");
  if (const auto d = base64url_decode(bytes)) {
    if (base64url_encode(*d) != bytes) fuzz::finding("a base64url text that decodes does not re-encode to itself");
  }

  // Packed doubles: bit-exact both ways.
  const std::size_t n = size / 8;
  const auto values = unpack_doubles(data, n * 8);
  if (values.size() != n) fuzz::finding("unpack_doubles count");
  const auto packed = pack_doubles(values);
  if (packed.size() != n * 8 || (n > 0 && std::memcmp(packed.data(), data, n * 8) != 0))
    fuzz::finding("pack_doubles is not bit-exact");

  // Cursors, for every sortable field and both directions (the first byte picks one).
  if (size == 0) return 0;
  std::vector<const FieldInfo*> sortable;
  for (const auto& f : fields())
    if (f.sortable) sortable.push_back(&f);
  const FieldInfo& sort = *sortable[data[0] % sortable.size()];
  const bool desc = (data[0] / sortable.size()) % 2;
  const std::string text(bytes.substr(1));
  try {
    const Cursor c = decode_cursor(text, sort, desc);
    const Cursor again = decode_cursor(encode_cursor(c), sort, desc);
    if (again.id != c.id || again.field != c.field || again.null_phase != c.null_phase ||
        again.value.index() != c.value.index())
      fuzz::finding("a decoded cursor does not survive encode/decode");
  } catch (const db::QueryError&) {
    // refused: fine
  } catch (const std::exception& e) {
    fuzz::unexpected(e, "decode_cursor");
  }
  return 0;
}
