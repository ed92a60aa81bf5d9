#pragma once
// The written pages of GET /api/v1/runs, kept while the store has not changed. A page is keyed
// by its query (the decoded parameters) and the store's list_version() taken before the page was
// read (db/store.hpp says why that order makes a hit never stale); pages holding queued or running
// runs are not kept (their progress lives in memory). Entries of an older version are dropped
// as soon as a newer one is stored. Bounded in bytes; thread-safe.

#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

namespace eelab::server {

class ListPageCache {
 public:
  explicit ListPageCache(std::size_t max_bytes) : max_bytes_(max_bytes) {}

  // The key of a query: its parameters in order, separated so that no two queries share one.
  static std::string key_of(const std::map<std::string, std::string>& query);

  std::optional<std::string> find(const std::string& key, std::uint64_t version) const;
  // Keeps `body` under (key, version) unless a newer version is kept already; a newer version
  // drops every older page. A body larger than the whole budget is not kept.
  void put(const std::string& key, std::uint64_t version, const std::string& body);

  std::size_t bytes() const;
  std::size_t entries() const;

 private:
  const std::size_t max_bytes_;
  mutable std::mutex mutex_;
  std::uint64_t version_ = 0;
  std::size_t bytes_ = 0;
  std::unordered_map<std::string, std::string> pages_;  // of version_
};

}  // namespace eelab::server
