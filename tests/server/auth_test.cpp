// Bearer tokens (server/auth.hpp); the bind rules are in server_config_test.cpp.
#include "server/auth.hpp"

#include <gtest/gtest.h>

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
