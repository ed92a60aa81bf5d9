#include "api/json_writer.hpp"

namespace eelab::api {

JsonWriter::JsonWriter(std::string& out)
    : out_(out), numbers_(nlohmann::detail::output_adapter<char, std::string>(out), ' ',
                          nlohmann::json::error_handler_t::replace) {}

void JsonWriter::separate() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_.empty()) {
    if (!first_.back()) out_ += ',';
    first_.back() = false;
  }
}

void JsonWriter::begin_object() {
  separate();
  out_ += '{';
  first_.push_back(true);
}
void JsonWriter::end_object() {
  out_ += '}';
  first_.pop_back();
}
void JsonWriter::begin_array() {
  separate();
  out_ += '[';
  first_.push_back(true);
}
void JsonWriter::end_array() {
  out_ += ']';
  first_.pop_back();
}

void JsonWriter::key(std::string_view k) {
  value(k);
  out_ += ':';
  after_key_ = true;
}

void JsonWriter::value(std::string_view s) {
  separate();
  // Printable ASCII without '"' or '\\' is written as it is; anything else (escapes, UTF-8,
  // invalid bytes) by nlohmann's serializer, so the two writers cannot disagree.
  bool plain = true;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7F || c == '"' || c == '\\') {
      plain = false;
      break;
    }
  }
  if (plain) {
    out_ += '"';
    out_.append(s);
    out_ += '"';
  } else {
    numbers_.dump(nlohmann::json(std::string(s)), false, false, 0);
  }
}

void JsonWriter::value(double d) {
  separate();
  numbers_.dump(nlohmann::json(d), false, false, 0);
}

void JsonWriter::value(std::int64_t i) {
  separate();
  numbers_.dump(nlohmann::json(i), false, false, 0);
}

void JsonWriter::value(bool b) {
  separate();
  out_ += b ? "true" : "false";
}

void JsonWriter::null() {
  separate();
  out_ += "null";
}

void JsonWriter::value(const std::vector<std::string>& strings) {
  begin_array();
  for (const auto& s : strings) value(std::string_view(s));
  end_array();
}

void JsonWriter::raw(std::string_view json_text) {
  separate();
  out_.append(json_text);
}

}  // namespace eelab::api
