// The PostgreSQL backend as a module (db/internal/postgres_module.hpp, postgres_loader.hpp): the
// eelab binary does not link libpq, loads build/eelab-postgres.so only for a postgresql:// store,
// and says which file it looked for, and why it could not load it, when the module is missing or
// broken. Runs the real binary (EELAB_BINARY) and copies of it in a temporary directory.
#include <dlfcn.h>
#include <gnu/libc-version.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/process_outcome.hpp"

namespace fs = std::filesystem;
using eelab::test::slurp;

namespace {

struct Outcome {
  int code;
  std::string err;
};

// A URL whose server refuses at once (port 1 on loopback): the module must load before libpq
// can say so.
const char* kRefusedUrl = "postgresql://eelab@127.0.0.1:1/eelab?connect_timeout=5";

class PostgresModule : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("eelab-pgmodule-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `binary args` without EELAB_POSTGRES_MODULE (unless `env` sets it), stderr kept.
  Outcome run(const std::string& binary, const std::string& args, const std::string& env = "") {
    const std::string cmd = "env -u EELAB_POSTGRES_MODULE " + env + " " + binary + " " + args +
                            " </dev/null >/dev/null 2>" + (dir_ / "err").string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir_ / "err")};
  }
  // A copy of eelab and of eelab-serve (cli/sibling_program.hpp) in the temporary directory, with
  // no module next to them.
  std::string lone_copy() {
    const fs::path copy = dir_ / "eelab";
    fs::copy_file(EELAB_BINARY, copy);
    fs::copy_file(EELAB_SERVE_BINARY, dir_ / "eelab-serve");
    return copy.string();
  }
  fs::path dir_;
};

}  // namespace

TEST_F(PostgresModule, TheBinaryDoesNotLinkLibpq) {
  FILE* p = ::popen(("readelf -d " + std::string(EELAB_BINARY)).c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string text;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  ASSERT_EQ(::pclose(p), 0) << "readelf failed";
  ASSERT_NE(text.find("(NEEDED)"), std::string::npos) << text;
  EXPECT_EQ(text.find("libpq"), std::string::npos) << text;
  EXPECT_EQ(text.find("libpqxx"), std::string::npos) << text;
}

TEST_F(PostgresModule, LoadsFromBesideTheBinaryForAPostgresqlUrl) {
  // The module loads (every symbol resolved: RTLD_NOW) and libpq itself reports the refusal.
  const auto o = run(EELAB_BINARY, std::string("worker --db '") + kRefusedUrl + "'");
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find("cannot connect"), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("eelab-postgres.so"), std::string::npos) << o.err;
}

TEST_F(PostgresModule, AMissingModuleIsNamedWithTheLoadersReason) {
  const std::string copy = lone_copy();
  // Without a postgresql:// store the module is never looked for.
  const auto version = run(copy, "--version");
  EXPECT_EQ(version.code, 0) << version.err;
  const auto o = run(copy, std::string("worker --db '") + kRefusedUrl + "'");
  EXPECT_EQ(o.code, 1) << o.err;
  const std::string path = (dir_ / "eelab-postgres.so").string();
  EXPECT_NE(o.err.find("the PostgreSQL backend is the module " + path + ", which cannot be loaded"), std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("No such file or directory"), std::string::npos) << o.err;  // dlerror()
  EXPECT_EQ(o.err.find("cannot connect"), std::string::npos) << o.err;
}

TEST_F(PostgresModule, AFileThatIsNoModuleIsRefusedWithTheLoadersReason) {
  const std::string copy = lone_copy();
  std::ofstream(dir_ / "eelab-postgres.so") << std::string(256, 'x');  // longer than an ELF header
  const auto o = run(copy, std::string("serve --port 18573 --db '") + kRefusedUrl + "'");
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find((dir_ / "eelab-postgres.so").string() + ", which cannot be loaded"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("invalid ELF header"), std::string::npos) << o.err;  // dlerror()
}

TEST_F(PostgresModule, ASharedObjectWithoutTheEntryPointIsRefused) {
  // The C library (found from one of its functions) loads, but is not an eelab module. The
  // function is one the sanitizers do not intercept (with an interceptor, dladdr names the test).
  Dl_info libc{};
  ASSERT_NE(::dladdr(reinterpret_cast<void*>(&::gnu_get_libc_version), &libc), 0);
  ASSERT_NE(libc.dli_fname, nullptr);
  const auto o = run(EELAB_BINARY, std::string("worker --db '") + kRefusedUrl + "'",
                     "EELAB_POSTGRES_MODULE=" + std::string(libc.dli_fname));
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find("is not an eelab PostgreSQL module"), std::string::npos) << o.err;
}

TEST_F(PostgresModule, TheEnvironmentNamesAnotherPath) {
  const std::string elsewhere = (dir_ / "elsewhere.so").string();
  const auto o =
      run(EELAB_BINARY, std::string("worker --db '") + kRefusedUrl + "'", "EELAB_POSTGRES_MODULE=" + elsewhere);
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find("the PostgreSQL backend is the module " + elsewhere), std::string::npos) << o.err;
}

TEST_F(PostgresModule, ASymbolicLinkToTheBinaryFindsTheModuleBesideItsTarget) {
  // docker/Dockerfile's layout: /usr/local/bin/eelab -> /usr/local/lib/eelab/eelab.
  const fs::path link = dir_ / "eelab";
  fs::create_symlink(fs::absolute(EELAB_BINARY), link);
  const auto o = run(link.string(), std::string("worker --db '") + kRefusedUrl + "'");
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find("cannot connect"), std::string::npos) << o.err;
}
