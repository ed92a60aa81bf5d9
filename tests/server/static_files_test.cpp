// Static files: content types, caching, traversal refused (server/static_files.hpp).
#include "server/static_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace eelab::server;

class StaticFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base = fs::temp_directory_path() / ("eelab-static-" + std::to_string(::getpid()));
    fs::create_directories(base / "root" / "js");
    std::ofstream(base / "root" / "index.html") << "<!doctype html><title>eelab</title>";
    std::ofstream(base / "root" / "js" / "app.js") << "export const x = 1;";
    std::ofstream(base / "secret.txt") << "outside";
    fs::create_symlink(base / "secret.txt", base / "root" / "link.txt");
  }
  void TearDown() override { fs::remove_all(base); }
  HttpResponse get(const std::string& path, const std::string& etag = "") {
    HttpRequest r;
    r.method = "GET";
    r.path = path;
    if (!etag.empty()) r.headers["if-none-match"] = etag;
    return StaticFiles(base / "root").serve(r);
  }
  fs::path base;
};

TEST_F(StaticFilesTest, ServesIndexAndAssetsWithTypesAndCaching) {
  auto r = get("/");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "text/html; charset=utf-8");
  EXPECT_NE(r.body.find("eelab"), std::string::npos);
  r = get("/js/app.js");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "text/javascript; charset=utf-8");
  std::string etag;
  for (auto& [k, v] : r.headers)
    if (k == "ETag") etag = v;
  ASSERT_FALSE(etag.empty());
  EXPECT_EQ(get("/js/app.js", etag).status, 304);
}

TEST_F(StaticFilesTest, RefusesTraversal) {
  for (const char* p :
       {"/../secret.txt", "/js/../../secret.txt", "/link.txt", "/nope.html", "/js/..", "/..\\secret.txt"})
    EXPECT_EQ(get(p).status, 404) << p;
}
