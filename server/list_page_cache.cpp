// The list-page cache (server/list_page_cache.hpp).
#include "server/list_page_cache.hpp"

namespace eelab::server {

std::string ListPageCache::key_of(const std::map<std::string, std::string>& query) {
  // Decoded names and values may hold any byte: each is prefixed by its length.
  std::string key;
  for (const auto& [name, value] : query) {
    key += std::to_string(name.size()) + ':' + name + std::to_string(value.size()) + ':' + value;
  }
  return key;
}

std::optional<std::string> ListPageCache::find(const std::string& key, std::uint64_t version) const {
  std::lock_guard lock(mutex_);
  if (version != version_) return std::nullopt;
  auto it = pages_.find(key);
  if (it == pages_.end()) return std::nullopt;
  return it->second;
}

void ListPageCache::put(const std::string& key, std::uint64_t version, const std::string& body) {
  const std::size_t size = key.size() + body.size();
  if (size > max_bytes_) return;
  std::lock_guard lock(mutex_);
  if (version < version_) return;
  if (version > version_) {
    pages_.clear();
    bytes_ = 0;
    version_ = version;
  }
  if (auto it = pages_.find(key); it != pages_.end()) {
    bytes_ -= key.size() + it->second.size();
    pages_.erase(it);
  }
  if (bytes_ + size > max_bytes_) {  // full: start over (the pages refill on demand)
    pages_.clear();
    bytes_ = 0;
  }
  bytes_ += size;
  pages_.emplace(key, body);  // the one copy, made only when the page is kept
}

std::size_t ListPageCache::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

std::size_t ListPageCache::entries() const {
  std::lock_guard lock(mutex_);
  return pages_.size();
}

}  // namespace eelab::server
