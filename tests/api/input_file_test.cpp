// api/input_file.hpp: a file read whole up to a limit, or the reason it cannot be. The reasons are
// the C library's strerror texts for the errno that open(2)/read(2) set (POSIX: ENOENT, EISDIR).
#include "api/input_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using eelab::api::read_input_file;

namespace {

class InputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("eelab-input-file-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

}  // namespace

TEST_F(InputFileTest, ReadsTheWholeFileByteForByte) {
  std::string text(200000, '\0');  // longer than one read, with NUL bytes
  for (std::size_t i = 0; i < text.size(); ++i) text[i] = static_cast<char>(i * 7919 % 256);
  const auto f = read_input_file(write("a.json", text));
  ASSERT_TRUE(f.ok()) << f.error;
  EXPECT_EQ(f.text, text);
}

TEST_F(InputFileTest, TheLimitIsInclusive) {
  const std::string path = write("b.json", std::string(1000, 'x'));
  EXPECT_TRUE(read_input_file(path, 1000).ok());
  const auto f = read_input_file(path, 999);
  EXPECT_EQ(f.error, "longer than 999 bytes");
  EXPECT_TRUE(f.text.empty());
}

TEST_F(InputFileTest, ADeviceThatNeverEndsStopsAtTheLimit) {
  const auto f = read_input_file("/dev/zero", 1 << 20);
  EXPECT_EQ(f.error, "longer than 1048576 bytes");
}

TEST_F(InputFileTest, MissingFilesAndDirectoriesGiveTheSystemsReason) {
  EXPECT_EQ(read_input_file((dir_ / "missing.json").string()).error, std::strerror(ENOENT));
  EXPECT_EQ(read_input_file(dir_.string()).error, std::strerror(EISDIR));
  EXPECT_TRUE(read_input_file(write("empty.json", "")).ok());  // empty is read: the parser says what is wrong
}
