#include "server/tls_context.hpp"

#include <openssl/err.h>
#include <openssl/ssl.h>

#include <fstream>
#include <stdexcept>

namespace eelab::server {

namespace ssl = boost::asio::ssl;

namespace {

// OpenSSL's reason for a failure ("no start line", "key values mismatch"): Asio takes the first
// error off OpenSSL's queue into `ec`; the rest of the queue is cleared.
std::string openssl_reason(const boost::system::error_code& ec = {}) {
  std::string reason = ec ? ec.message() : "";
  while (const unsigned long e = ERR_get_error())
    if (const char* r = ERR_reason_error_string(e); r && reason.empty()) reason = r;
  return reason.empty() ? "unknown OpenSSL error" : reason;
}

void readable(const std::string& option, const std::string& file) {
  std::ifstream in(file);
  if (!in || in.peek() == std::ifstream::traits_type::eof())
    throw std::invalid_argument(option + " = \"" + file + "\": cannot read it (or it is empty)");
}

}  // namespace

std::shared_ptr<ssl::context> make_tls_context(const std::string& cert_file, const std::string& key_file) {
  readable("--tls-cert", cert_file);
  readable("--tls-key", key_file);
  auto ctx = std::make_shared<ssl::context>(ssl::context::tls_server);
  ctx->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 | ssl::context::no_sslv3 |
                   ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 | ssl::context::single_dh_use);
  SSL_CTX* native = ctx->native_handle();
  SSL_CTX_set_min_proto_version(native, TLS1_2_VERSION);
  // An encrypted key would make OpenSSL ask for a pass phrase on the terminal: answer none.
  ctx->set_password_callback([](std::size_t, ssl::context::password_purpose) { return std::string(); });
  ERR_clear_error();
  boost::system::error_code ec;
  ctx->use_certificate_chain_file(cert_file, ec);
  if (ec)
    throw std::invalid_argument("--tls-cert = \"" + cert_file + "\": not a PEM certificate (" + openssl_reason(ec) +
                                ")");
  ctx->use_private_key_file(key_file, ssl::context::pem, ec);
  if (ec) {
    const std::string reason = openssl_reason(ec);
    if (reason.find("mismatch") != std::string::npos)
      throw std::invalid_argument("--tls-key = \"" + key_file + "\" is not the private key of --tls-cert = \"" +
                                  cert_file + "\" (" + reason + ")");
    throw std::invalid_argument("--tls-key = \"" + key_file + "\": not an unencrypted PEM private key (" + reason +
                                ")");
  }
  if (SSL_CTX_check_private_key(native) != 1)
    throw std::invalid_argument("--tls-key = \"" + key_file + "\" is not the private key of --tls-cert = \"" +
                                cert_file + "\" (" + openssl_reason() + ")");
  return ctx;
}

}  // namespace eelab::server
