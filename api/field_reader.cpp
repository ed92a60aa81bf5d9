#include "api/field_reader.hpp"

#include <cmath>
#include <sstream>

namespace eelab::api {

namespace {
std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

std::string Range::text(const std::string& name) const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  std::string t;
  if (has_lo) t += fmt(lo) + (lo_open ? " < " : " <= ");
  t += name;
  if (has_hi) t += std::string(hi_open ? " < " : " <= ") + fmt(hi);
  if (!has_lo && !has_hi) t += " finite";
  return t;
}

FieldReader::FieldReader(const nlohmann::json* object, std::string path, std::vector<FieldError>& errors)
    : obj_(object), path_(std::move(path)), errors_(errors) {
  if (obj_ && !obj_->is_object()) {
    errors_.push_back({path_, *obj_, "must be an object"});
    obj_ = nullptr;
  }
}

bool FieldReader::has(const char* key) const { return obj_ && obj_->contains(key); }

const nlohmann::json* FieldReader::get(const char* key) {
  known_.insert(key);
  if (!obj_) return nullptr;
  auto it = obj_->find(key);
  return it == obj_->end() ? nullptr : &*it;
}

void FieldReader::fail(const std::string& key, const nlohmann::json& value, const std::string& limit) {
  errors_.push_back({field(key), value, limit});
}

double FieldReader::number(const char* key, double fallback, const Range& range) {
  const auto* v = get(key);
  if (!v) return fallback;
  if (!v->is_number()) {
    fail(key, *v, "must be a number; " + range.text(key));
    return fallback;
  }
  const double d = v->get<double>();
  if (!std::isfinite(d) || !range.contains(d)) {
    fail(key, *v, range.text(key));
    return fallback;
  }
  return d;
}

int FieldReader::integer(const char* key, int fallback, int lo, int hi) {
  const auto* v = get(key);
  if (!v) return fallback;
  const std::string limit = std::to_string(lo) + " <= " + key + " <= " + std::to_string(hi) + ", an integer";
  if (!v->is_number()) {
    fail(key, *v, limit);
    return fallback;
  }
  const double d = v->get<double>();
  if (!std::isfinite(d) || d != std::floor(d) || d < lo || d > hi) {
    fail(key, *v, limit);
    return fallback;
  }
  return static_cast<int>(d);
}

bool FieldReader::boolean(const char* key, bool fallback) {
  const auto* v = get(key);
  if (!v) return fallback;
  if (!v->is_boolean()) {
    fail(key, *v, "must be true or false");
    return fallback;
  }
  return v->get<bool>();
}

std::string FieldReader::choice(const char* key, const std::string& fallback, const std::vector<std::string>& options) {
  const auto* v = get(key);
  if (!v) return fallback;
  std::string limit = "one of";
  for (const auto& o : options) limit += " \"" + o + "\"";
  if (!v->is_string()) {
    fail(key, *v, limit);
    return fallback;
  }
  const auto s = v->get<std::string>();
  for (const auto& o : options)
    if (o == s) return s;
  fail(key, *v, limit);
  return fallback;
}

std::vector<double> FieldReader::numbers(const char* key, const std::vector<double>& fallback, std::size_t size,
                                         const Range& range) {
  const auto* v = get(key);
  if (!v) return fallback;
  if (!v->is_array() || v->size() != size) {
    fail(key, *v, "must be an array of " + std::to_string(size) + " numbers");
    return fallback;
  }
  std::vector<double> out(size);
  bool ok = true;
  for (std::size_t i = 0; i < size; ++i) {
    const auto& e = (*v)[i];
    const std::string name = std::string(key) + "[" + std::to_string(i) + "]";
    if (!e.is_number() || !std::isfinite(e.get<double>()) || !range.contains(e.get<double>())) {
      fail(name, e, range.text(name));
      ok = false;
    } else {
      out[i] = e.get<double>();
    }
  }
  return ok ? out : fallback;
}

std::optional<std::vector<std::vector<double>>> FieldReader::matrix(const char* key, std::size_t size) {
  const auto* v = get(key);
  if (!v) return std::nullopt;
  const std::string shape =
      "must be a " + std::to_string(size) + "x" + std::to_string(size) + " array of finite numbers";
  if (!v->is_array() || v->size() != size) {
    fail(key, *v, shape);
    return std::nullopt;
  }
  std::vector<std::vector<double>> m(size, std::vector<double>(size));
  for (std::size_t i = 0; i < size; ++i) {
    const auto& row = (*v)[i];
    if (!row.is_array() || row.size() != size) {
      fail(std::string(key) + "[" + std::to_string(i) + "]", row, shape);
      return std::nullopt;
    }
    for (std::size_t j = 0; j < size; ++j) {
      if (!row[j].is_number() || !std::isfinite(row[j].get<double>()) || std::abs(row[j].get<double>()) > 1e12) {
        fail(std::string(key) + "[" + std::to_string(i) + "][" + std::to_string(j) + "]", row[j],
             "a finite number with magnitude <= 1e12");
        return std::nullopt;
      }
      m[i][j] = row[j].get<double>();
    }
  }
  return m;
}

const nlohmann::json* FieldReader::object(const char* key) {
  const auto* v = get(key);
  if (v && !v->is_object()) {
    fail(key, *v, "must be an object");
    return nullptr;
  }
  return v;
}

void FieldReader::finish() {
  if (!obj_) return;
  for (auto it = obj_->begin(); it != obj_->end(); ++it)
    if (!known_.count(it.key())) fail(it.key(), *it, "unknown field");
}

}  // namespace eelab::api
