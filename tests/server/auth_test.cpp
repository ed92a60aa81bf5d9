// Bearer tokens and the bind rule (server/auth.hpp, server/server_config.hpp).
#include "server/auth.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace eelab::server;

TEST(Auth, ConstantTimeEqual) {
  EXPECT_TRUE(constant_time_equal("abcdefghijklmnop", "abcdefghijklmnop"));
  EXPECT_FALSE(constant_time_equal("abcdefghijklmnop", "abcdefghijklmnoq"));
  EXPECT_FALSE(constant_time_equal("abc", "abcd"));
  EXPECT_FALSE(constant_time_equal("", "a"));
}

TEST(Auth, WritesNeedTheTokenReadsOnlyWithAuthReads) {
  ServerConfig c;
  c.auth_token = "0123456789abcdef0123";
  HttpRequest post;
  post.method = "POST";
  post.path = "/api/v1/runs";
  EXPECT_EQ(check_auth(c, post)->status, 401);
  post.headers["authorization"] = "Bearer wrong";
  EXPECT_EQ(check_auth(c, post)->status, 401);
  post.headers["authorization"] = "Bearer " + c.auth_token;
  EXPECT_FALSE(check_auth(c, post).has_value());
  HttpRequest get;
  get.method = "GET";
  get.path = "/api/v1/runs";
  EXPECT_FALSE(check_auth(c, get).has_value());
  c.auth_reads = true;
  EXPECT_EQ(check_auth(c, get)->status, 401);
  get.path = "/api/v1/health";
  EXPECT_FALSE(check_auth(c, get).has_value());
}

TEST(ServerConfig, NonLoopbackNeedsTokenOrInsecure) {
  auto c = parse_server_config({"--host", "0.0.0.0"});
  EXPECT_THROW(finalize_server_config(c), std::invalid_argument);
  c = parse_server_config({"--host", "0.0.0.0", "--insecure"});
  EXPECT_NO_THROW(finalize_server_config(c));
  const auto token = std::filesystem::temp_directory_path() / ("eelab-token-" + std::to_string(::getpid()));
  std::ofstream(token) << "s3cret-token-of-enough-length\n";
  c = parse_server_config({"--host", "0.0.0.0", "--auth-token-file", token.string()});
  EXPECT_NO_THROW(finalize_server_config(c));
  EXPECT_EQ(c.auth_token, "s3cret-token-of-enough-length");
  std::filesystem::remove(token);
  c = parse_server_config({});
  EXPECT_EQ(c.host, "127.0.0.1");
  EXPECT_NO_THROW(finalize_server_config(c));
  EXPECT_THROW(parse_server_config({"--port", "70000"}), std::invalid_argument);
  EXPECT_THROW(parse_server_config({"--workers", "x"}), std::invalid_argument);
  EXPECT_THROW(parse_server_config({"--bogus"}), std::invalid_argument);
}
