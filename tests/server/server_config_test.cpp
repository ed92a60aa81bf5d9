// The bind rules of `eelab serve` (server/server_config.hpp): a non-loopback address needs a
// token and TLS, or --insecure (which waives both); --tls-cert and --tls-key come together; the
// TLS options read their environment variables. finalize_server_config opens no socket, so the
// refusals come before any bind.
#include "server/server_config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace eelab::server;

namespace {

// A token file that lives as long as the test.
struct TokenFile {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("eelab-token-" + std::to_string(::getpid()));
  TokenFile() { std::ofstream(path) << "s3cret-token-of-enough-length\n"; }
  ~TokenFile() { std::filesystem::remove(path); }
};

// The message finalize_server_config throws, or "" when it accepts the configuration.
std::string refusal(const std::vector<std::string>& args) {
  auto c = parse_server_config(args);
  try {
    finalize_server_config(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ServerConfig, NonLoopbackNeedsTokenOrInsecure) {
  EXPECT_NE(refusal({"--host", "0.0.0.0"}).find("--auth-token-file"), std::string::npos);
  EXPECT_EQ(refusal({"--host", "0.0.0.0", "--insecure"}), "");
  TokenFile token;
  auto c = parse_server_config({"--host", "127.0.0.1", "--auth-token-file", token.path.string()});
  EXPECT_NO_THROW(finalize_server_config(c));
  EXPECT_EQ(c.auth_token, "s3cret-token-of-enough-length");
  c = parse_server_config({});
  EXPECT_EQ(c.host, "127.0.0.1");
  EXPECT_NO_THROW(finalize_server_config(c));
  EXPECT_THROW(parse_server_config({"--port", "70000"}), std::invalid_argument);
  EXPECT_THROW(parse_server_config({"--workers", "x"}), std::invalid_argument);
  EXPECT_THROW(parse_server_config({"--bogus"}), std::invalid_argument);
}

TEST(ServerConfig, NonLoopbackTokenNeedsTlsOrInsecure) {
  TokenFile token;
  const std::string t = token.path.string();
  const std::string clear = refusal({"--host", "0.0.0.0", "--auth-token-file", t});
  EXPECT_NE(clear.find("clear text"), std::string::npos) << clear;
  EXPECT_NE(clear.find("--tls-cert"), std::string::npos) << clear;
  EXPECT_NE(clear.find("--insecure"), std::string::npos) << clear;
  EXPECT_NE(refusal({"--host", "10.1.2.3", "--auth-token-file", t}), "");
  // The files are read later (make_tls_context): the rule looks at the options only.
  EXPECT_EQ(refusal({"--host", "0.0.0.0", "--auth-token-file", t, "--tls-cert", "c.pem", "--tls-key", "k.pem"}), "");
  EXPECT_EQ(refusal({"--host", "0.0.0.0", "--auth-token-file", t, "--insecure"}), "");
  // Loopback is unchanged: a token without TLS, TLS without a token.
  EXPECT_EQ(refusal({"--host", "127.0.0.1", "--auth-token-file", t}), "");
  EXPECT_EQ(refusal({"--host", "::1", "--auth-token-file", t}), "");
  EXPECT_EQ(refusal({"--tls-cert", "c.pem", "--tls-key", "k.pem"}), "");
  // TLS without a token off loopback is still "no authentication": the first rule.
  EXPECT_NE(refusal({"--host", "0.0.0.0", "--tls-cert", "c.pem", "--tls-key", "k.pem"}).find("--auth-token-file"),
            std::string::npos);
}

TEST(ServerConfig, TlsCertAndKeyComeTogether) {
  EXPECT_NE(refusal({"--tls-cert", "c.pem"}).find("--tls-cert needs --tls-key"), std::string::npos);
  EXPECT_NE(refusal({"--tls-key", "k.pem"}).find("--tls-key needs --tls-cert"), std::string::npos);
  auto c = parse_server_config({"--tls-cert", "c.pem", "--tls-key", "k.pem"});
  EXPECT_TRUE(c.tls());
  EXPECT_EQ(c.tls_cert_file, "c.pem");
  EXPECT_EQ(c.tls_key_file, "k.pem");
  EXPECT_FALSE(parse_server_config({}).tls());
  EXPECT_THROW(parse_server_config({"--tls-cert"}), std::invalid_argument);  // no value
}

TEST(ServerConfig, TlsOptionsReadTheEnvironmentAndTheCommandLineWins) {
  ::setenv("EELAB_TLS_CERT", "env-cert.pem", 1);
  ::setenv("EELAB_TLS_KEY", "env-key.pem", 1);
  auto c = parse_server_config({});
  EXPECT_EQ(c.tls_cert_file, "env-cert.pem");
  EXPECT_EQ(c.tls_key_file, "env-key.pem");
  c = parse_server_config({"--tls-cert", "cli-cert.pem"});
  EXPECT_EQ(c.tls_cert_file, "cli-cert.pem");
  EXPECT_EQ(c.tls_key_file, "env-key.pem");
  ::unsetenv("EELAB_TLS_CERT");
  ::unsetenv("EELAB_TLS_KEY");
}

TEST(ServerConfig, HelpListsTheTlsOptions) {
  const std::string help = kServeHelp;
  for (const char* option : {"--tls-cert FILE", "--tls-key FILE", "--insecure"})
    EXPECT_NE(help.find(option), std::string::npos) << option;
}

TEST(ServerConfig, ListCacheMegabytes) {
  EXPECT_EQ(parse_server_config({}).list_cache_mb, 32);
  EXPECT_EQ(parse_server_config({"--list-cache-mb", "0"}).list_cache_mb, 0);  // no pages kept
  for (const char* bad : {"-1", "4097", "1.5", ""}) {
    try {
      parse_server_config({"--list-cache-mb", bad});
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--list-cache-mb"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("0..4096"), std::string::npos) << e.what();
    }
  }
  EXPECT_NE(std::string(kServeHelp).find("--list-cache-mb"), std::string::npos);
}

TEST(ServerConfig, ATokenFileThatIsNoTokenFileIsRefusedWithItsReason) {
  // A directory read as empty ("at least 16 characters"); /dev/zero was read until memory ran out.
  const std::string dir = std::filesystem::temp_directory_path().string();
  EXPECT_EQ(refusal({"--auth-token-file", dir}),
            "--auth-token-file = \"" + dir + "\": cannot read it (Is a directory)");
  EXPECT_EQ(refusal({"--auth-token-file", "/dev/zero"}),
            "--auth-token-file = \"/dev/zero\": cannot read it (longer than 65536 bytes)");
}
