#include "server/static_files.hpp"

#include <fstream>
#include <sstream>

namespace eelab::server {

namespace fs = std::filesystem;

StaticFiles::StaticFiles(fs::path root) {
  std::error_code ec;
  root_ = fs::weakly_canonical(root, ec);
  if (ec) root_ = root;
}

std::string StaticFiles::content_type(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".txt" || ext == ".md") return "text/plain; charset=utf-8";
  if (ext == ".csv") return "text/csv; charset=utf-8";
  if (ext == ".woff2") return "font/woff2";
  return "application/octet-stream";
}

HttpResponse StaticFiles::serve(const HttpRequest& req) const {
  auto not_found = [&] { return problem_response(404, "Not found", "no resource at " + req.path); };
  if (req.method != "GET" && req.method != "HEAD") {
    auto r = problem_response(405, "Method not allowed", req.method + " is not allowed on static files");
    r.set_header("Allow", "GET, HEAD");
    return r;
  }
  if (root_.empty() || req.path.empty() || req.path[0] != '/' || req.path.find('\0') != std::string::npos)
    return not_found();
  // Reject any dot-dot segment outright, then check the resolved path stays under the root.
  std::string rel = req.path.substr(1);
  for (std::size_t i = 0; i <= rel.size();) {
    auto j = rel.find('/', i);
    if (j == std::string::npos) j = rel.size();
    if (rel.compare(i, j - i, "..") == 0 && j - i == 2) return not_found();
    i = j + 1;
  }
  fs::path file = root_ / rel;
  std::error_code ec;
  if (rel.empty() || fs::is_directory(file, ec)) file /= "index.html";
  const fs::path real = fs::weakly_canonical(file, ec);
  if (ec) return not_found();
  const auto [root_end, _] = std::mismatch(root_.begin(), root_.end(), real.begin(), real.end());
  if (root_end != root_.end() || !fs::is_regular_file(real, ec)) return not_found();

  const auto size = fs::file_size(real, ec);
  const auto mtime = fs::last_write_time(real, ec).time_since_epoch().count();
  std::ostringstream etag;
  etag << "\"" << std::hex << size << "-" << mtime << "\"";
  HttpResponse r;
  r.content_type = content_type(real);
  r.set_header("ETag", etag.str());
  r.set_header("Cache-Control", real.extension() == ".html" ? "no-cache" : "public, max-age=3600");
  r.set_header("X-Content-Type-Options", "nosniff");
  if (req.header("if-none-match") == etag.str()) {
    r.status = 304;
    return r;
  }
  std::ifstream in(real, std::ios::binary);
  if (!in) return not_found();
  std::ostringstream body;
  body << in.rdbuf();
  r.body = body.str();
  return r;
}

}  // namespace eelab::server
