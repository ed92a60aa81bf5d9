// server/tls_context.hpp: the PEM files of --tls-cert/--tls-key. The certificates are made here
// with OpenSSL's API (a P-256 key, self-signed), so the test needs no `openssl` command.
#include "server/tls_context.hpp"

#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace eelab::server;
namespace fs = std::filesystem;

namespace {

struct TlsFiles {
  fs::path dir = fs::temp_directory_path() / ("eelab-tls-" + std::to_string(::getpid()));
  TlsFiles() { fs::create_directories(dir); }
  ~TlsFiles() { fs::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }

  // A fresh key (key_name) and its self-signed certificate (cert_name).
  void make_pair(const std::string& cert_name, const std::string& key_name) const {
    EVP_PKEY* key = EVP_EC_gen("P-256");
    ASSERT_NE(key, nullptr);
    X509* cert = X509_new();
    ASN1_INTEGER_set(X509_get_serialNumber(cert), 1);
    X509_gmtime_adj(X509_getm_notBefore(cert), 0);
    X509_gmtime_adj(X509_getm_notAfter(cert), 3600);
    X509_set_pubkey(cert, key);
    X509_NAME* name = X509_get_subject_name(cert);
    X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>("localhost"), -1, -1,
                               0);
    X509_set_issuer_name(cert, name);
    ASSERT_GT(X509_sign(cert, key, EVP_sha256()), 0);
    FILE* f = std::fopen(path(cert_name).c_str(), "w");
    PEM_write_X509(f, cert);
    std::fclose(f);
    f = std::fopen(path(key_name).c_str(), "w");
    PEM_write_PrivateKey(f, key, nullptr, nullptr, 0, nullptr, nullptr);
    std::fclose(f);
    X509_free(cert);
    EVP_PKEY_free(key);
  }
};

std::string refusal(const std::string& cert, const std::string& key) {
  try {
    make_tls_context(cert, key);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TlsContext, AcceptsAMatchingPairAndRefusesTlsBelow12) {
  TlsFiles f;
  f.make_pair("cert.pem", "key.pem");
  const auto ctx = make_tls_context(f.path("cert.pem"), f.path("key.pem"));
  ASSERT_NE(ctx, nullptr);
  EXPECT_EQ(SSL_CTX_get_min_proto_version(ctx->native_handle()), TLS1_2_VERSION);
}

TEST(TlsContext, NamesTheOptionAndTheFileOfEachFault) {
  TlsFiles f;
  f.make_pair("cert.pem", "key.pem");
  f.make_pair("other-cert.pem", "other-key.pem");
  std::ofstream(f.path("garbage.pem")) << "not a certificate\n";
  std::ofstream(f.path("empty.pem"));

  std::string m = refusal(f.path("missing.pem"), f.path("key.pem"));
  EXPECT_NE(m.find("--tls-cert = \"" + f.path("missing.pem") + "\": cannot read it"), std::string::npos) << m;
  m = refusal(f.path("cert.pem"), f.path("missing.pem"));
  EXPECT_NE(m.find("--tls-key = \"" + f.path("missing.pem") + "\": cannot read it"), std::string::npos) << m;
  m = refusal(f.path("empty.pem"), f.path("key.pem"));
  EXPECT_NE(m.find("--tls-cert"), std::string::npos) << m;
  m = refusal(f.path("garbage.pem"), f.path("key.pem"));
  EXPECT_NE(m.find("--tls-cert = \"" + f.path("garbage.pem") + "\": not a PEM certificate"), std::string::npos) << m;
  m = refusal(f.path("cert.pem"), f.path("garbage.pem"));
  EXPECT_NE(m.find("--tls-key = \"" + f.path("garbage.pem") + "\": not an unencrypted PEM private key"),
            std::string::npos)
      << m;
  // The key file is a certificate: no key in it.
  m = refusal(f.path("cert.pem"), f.path("cert.pem"));
  EXPECT_NE(m.find("--tls-key"), std::string::npos) << m;
  m = refusal(f.path("cert.pem"), f.path("other-key.pem"));
  EXPECT_NE(m.find("is not the private key of --tls-cert"), std::string::npos) << m;
}
