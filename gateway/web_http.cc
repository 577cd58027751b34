#include "gateway/web_http.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <boost/asio/ip/address.hpp>

namespace hils::gateway::web {

namespace asio = boost::asio;
namespace fs = std::filesystem;

namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view ContentType(const fs::path& p) {
  const std::string ext = Lower(p.extension().string());
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".gif") return "image/gif";
  if (ext == ".webp") return "image/webp";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".woff") return "font/woff";
  if (ext == ".woff2") return "font/woff2";
  if (ext == ".ttf") return "font/ttf";
  if (ext == ".txt") return "text/plain; charset=utf-8";
  if (ext == ".glb") return "model/gltf-binary";
  if (ext == ".gltf") return "model/gltf+json";
  return "application/octet-stream";
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Host part of "host[:port]", "[v6]:port" or a URL "scheme://host[:port][/...]", lower case.
std::string HostName(std::string_view s) {
  if (const size_t scheme = s.find("://"); scheme != std::string_view::npos) {
    s = s.substr(scheme + 3);
  }
  s = s.substr(0, s.find('/'));
  if (!s.empty() && s[0] == '[') return Lower(s.substr(0, s.find(']') + 1));
  return Lower(s.substr(0, s.find(':')));
}

// "localhost" or a loopback address literal ("127.0.0.1", "127.1.2.3", "[::1]").
bool IsLoopbackName(const std::string& h) {
  if (h == "localhost") return true;
  const std::string bare =
      h.size() > 2 && h.front() == '[' && h.back() == ']' ? h.substr(1, h.size() - 2) : h;
  boost::system::error_code ec;
  const auto a = asio::ip::make_address(bare, ec);
  return !ec && a.is_loopback();
}

std::string BuiltInPage(const std::string& web_root) {
  return fmt::format(R"(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>hils gateway - web view</title>
<style>body{{font-family:sans-serif;max-width:40em;margin:3em auto;line-height:1.5}}
code{{background:#eee;padding:0 .2em}}</style></head>
<body><h1>hils gateway</h1>
<p>The gateway is running, but the web front end is not built: <code>{}/index.html</code> is
missing. Build it (web/, see docs/web_view.md) or start the gateway with
<code>--web-root DIR</code>.</p>
<p>The JSON interface works without it: <a href="/api/info">/api/info</a>,
<a href="/api/state">/api/state</a>, and state pushes on the WebSocket <code>/ws</code>.</p>
</body></html>
)",
                     web_root.empty() ? std::string("(no --web-root)") : web_root);
}

Reply Static(const std::string& path, const WebSite& site) {
  if (!site.HasFrontEnd()) {
    if (path != "/" && path != "/index.html") {
      return Error(http::status::not_found, "not found (front end not built)");
    }
    Reply r;
    r.content_type = "text/html; charset=utf-8";
    r.cache_control = "no-cache";
    r.body = BuiltInPage(site.web_root);
    return r;
  }
  std::string rel = path.substr(1);
  if (rel.empty() || rel.back() == '/') rel += "index.html";
  std::error_code ec;
  const fs::path full = fs::weakly_canonical(site.root / rel, ec);
  if (ec) return Error(http::status::not_found, "not found");
  // Stay inside the root even through symlinks.
  auto [r_end, f_it] = std::mismatch(site.root.begin(), site.root.end(), full.begin(), full.end());
  if (r_end != site.root.end()) return Error(http::status::not_found, "not found");
  if (!fs::is_regular_file(full, ec)) return Error(http::status::not_found, "not found");
  std::ifstream in(full, std::ios::binary);
  if (!in) return Error(http::status::not_found, "not found");
  std::ostringstream ss;
  ss << in.rdbuf();
  Reply r;
  r.content_type = std::string(ContentType(full));
  r.body = std::move(ss).str();
  r.cache_control = full.extension() == ".html" ? "no-cache" : "";
  return r;
}

}  // namespace

bool WebSite::HasFrontEnd() const {
  std::error_code ec;
  return !root.empty() && fs::is_regular_file(root / "index.html", ec);
}

void LimitRequest(http::request_parser<http::string_body>& parser) {
  parser.body_limit(kMaxRequestBody);
  parser.header_limit(kMaxRequestHeader);
}

std::optional<std::string> DecodePath(std::string_view target) {
  const size_t cut = target.find_first_of("?#");
  if (cut != std::string_view::npos) target = target.substr(0, cut);
  if (target.empty() || target[0] != '/') return std::nullopt;
  std::string out;
  out.reserve(target.size());
  for (size_t i = 0; i < target.size(); ++i) {
    if (target[i] != '%') {
      out += target[i];
      continue;
    }
    if (i + 2 >= target.size()) return std::nullopt;
    const int hi = HexDigit(target[i + 1]), lo = HexDigit(target[i + 2]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  if (out.find('\0') != std::string::npos || out.find('\\') != std::string::npos) {
    return std::nullopt;
  }
  size_t start = 1;
  while (start <= out.size()) {
    size_t end = out.find('/', start);
    if (end == std::string::npos) end = out.size();
    const std::string_view seg(out.data() + start, end - start);
    if (seg == "." || seg == "..") return std::nullopt;
    start = end + 1;
  }
  return out;
}

bool SameOrigin(const http::request<http::string_body>& req, bool loopback_listener) {
  const auto origin = req.find(http::field::origin);
  if (origin == req.end()) return true;
  const std::string o = HostName(std::string_view(origin->value().data(), origin->value().size()));
  if (IsLoopbackName(o)) return true;  // a page served from this machine (e.g. vite dev)
  const auto host = req.find(http::field::host);
  const std::string h =
      host == req.end() ? ""
                        : HostName(std::string_view(host->value().data(), host->value().size()));
  return !o.empty() && o == h && (!loopback_listener || IsLoopbackName(h));
}

Reply Error(http::status s, std::string text) {
  Reply r;
  r.status = s;
  r.body = std::move(text) + "\n";
  r.cache_control = "no-store";
  return r;
}

Reply Route(const http::request<http::string_body>& req, const WebSite& site) {
  if (req.method() != http::verb::get && req.method() != http::verb::head) {
    Reply r = Error(http::status::method_not_allowed, "only GET and HEAD");
    r.allow_header = true;
    return r;
  }
  const auto path = DecodePath(std::string_view(req.target().data(), req.target().size()));
  if (!path) return Error(http::status::bad_request, "bad path");
  if (*path == "/api/info" || *path == "/api/state") {
    Reply r;
    r.content_type = "application/json";
    r.cache_control = "no-store";
    r.body = *path == "/api/info" ? site.backend->InfoJson() : site.backend->StateJson();
    return r;
  }
  if (*path == "/ws") return Error(http::status::bad_request, "WebSocket upgrade required");
  if (path->rfind("/api/", 0) == 0) return Error(http::status::not_found, "no such API");
  return Static(*path, site);
}

}  // namespace hils::gateway::web
