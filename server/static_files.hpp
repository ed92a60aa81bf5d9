#pragma once
// Serves the static dashboard from a web root: "/" is index.html, content types by extension,
// ETag + If-None-Match (304), Cache-Control (no-cache for HTML, an hour for assets), and no
// path ever resolves outside the root (".." segments, symlinks out, NUL bytes: 404).

#include <filesystem>

#include "server/http_message.hpp"

namespace eelab::server {

class StaticFiles {
 public:
  explicit StaticFiles(std::filesystem::path root);
  HttpResponse serve(const HttpRequest& request) const;
  static std::string content_type(const std::filesystem::path& file);

 private:
  std::filesystem::path root_;
};

}  // namespace eelab::server
