// The list-page cache (server/list_page_cache.hpp): keys, versions, the byte budget.
#include "server/list_page_cache.hpp"

#include <gtest/gtest.h>

#include <set>

namespace eelab::server {
namespace {

TEST(ListPageCache, KeysTellEveryQueryApart) {
  // Values may hold the separators of a query string once decoded: no two of these may share a key.
  const std::map<std::string, std::string> queries[] = {
      {},
      {{"limit", "50"}},
      {{"limit", "5"}, {"sort", "0"}},
      {{"limit", "50"}, {"sort", ""}},
      {{"limit", "50&sort="}},
      {{"limit=50", ""}},
      {{"a", "1:b"}},
      {{"a", "1"}, {"b", ""}},
  };
  std::set<std::string> keys;
  for (const auto& q : queries) keys.insert(ListPageCache::key_of(q));
  EXPECT_EQ(keys.size(), std::size(queries));
  EXPECT_EQ(ListPageCache::key_of({{"sort", "-cot"}, {"limit", "50"}}),
            ListPageCache::key_of({{"limit", "50"}, {"sort", "-cot"}}))
      << "the same parameters in another order are the same query";
}

TEST(ListPageCache, APageIsFoundOnlyUnderItsVersion) {
  ListPageCache cache(1 << 20);
  EXPECT_FALSE(cache.find("q", 1));
  cache.put("q", 1, "page one");
  EXPECT_EQ(cache.find("q", 1).value_or(""), "page one");
  EXPECT_FALSE(cache.find("q", 2));
  EXPECT_FALSE(cache.find("other", 1));

  cache.put("r", 2, "page two");  // a newer version drops the older pages
  EXPECT_FALSE(cache.find("q", 1));
  EXPECT_EQ(cache.entries(), 1u);
  cache.put("q", 1, "late page of version one");  // read before version 2 was seen: not kept
  EXPECT_FALSE(cache.find("q", 1));
  EXPECT_EQ(cache.entries(), 1u);
  cache.put("r", 2, "page two again");
  EXPECT_EQ(cache.find("r", 2).value_or(""), "page two again");
  EXPECT_EQ(cache.bytes(), std::string("r").size() + std::string("page two again").size());
}

TEST(ListPageCache, StaysWithinItsBudget) {
  const std::size_t budget = 1000;
  ListPageCache cache(budget);
  cache.put("huge", 1, std::string(budget, 'x'));  // key + body over the budget: not kept
  EXPECT_FALSE(cache.find("huge", 1));
  for (int i = 0; i < 50; ++i) {
    cache.put("k" + std::to_string(i), 1, std::string(90, 'y'));
    EXPECT_LE(cache.bytes(), budget);
    EXPECT_TRUE(cache.find("k" + std::to_string(i), 1)) << "the page just kept";
  }
}

}  // namespace
}  // namespace eelab::server
