#pragma once
// The TLS server context of `eelab serve --tls-cert FILE --tls-key FILE` (OpenSSL through
// Boost.Asio): TLS 1.2 or later, the certificate chain and its private key from PEM files.
// make_tls_context throws std::invalid_argument naming the option and the file when a file
// cannot be read, is not PEM, the key is encrypted, or the key is not the certificate's.
#include <boost/asio/ssl/context.hpp>
#include <memory>
#include <string>

namespace eelab::server {

std::shared_ptr<boost::asio::ssl::context> make_tls_context(const std::string& cert_file, const std::string& key_file);

}  // namespace eelab::server
