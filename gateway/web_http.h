// The live web view's HTTP request handling, apart from the sockets (gateway/web_server.cc does
// the I/O): the request parser's limits, the target's decoding and checks, the WebSocket origin
// check, and the reply to each request (/api/*, static files of the web root, the built-in page).
// fuzz/web_fuzz.cc drives these on raw request bytes.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <boost/beast/http.hpp>

#include "gateway/web_server.h"

namespace hils::gateway::web {

namespace http = boost::beast::http;

inline constexpr size_t kMaxRequestBody = 64 * 1024;
inline constexpr size_t kMaxRequestHeader = 16 * 1024;
inline constexpr size_t kMaxWsMessage = 64 * 1024;

/// What the replies are made from.
struct WebSite {
  std::string web_root;        // as configured (named by the built-in page)
  std::filesystem::path root;  // web_root made absolute and canonical; empty = none
  WebBackend* backend = nullptr;
  /// True when root/index.html exists (else "/" is the built-in page).
  bool HasFrontEnd() const;
};

/// The body and header limits every request is read with (413 / 431 beyond them).
void LimitRequest(http::request_parser<http::string_body>& parser);

// The path of an origin-form request target, percent-decoded and checked: nullopt (400) for
// bad escapes, NUL, backslashes, or any "." / ".." segment.
std::optional<std::string> DecodePath(std::string_view target);

// False when the page that opened the socket may not write: a browser says (Origin) the page
// came from another site than the one it connected to (cross-site WebSocket use), or, on a
// loopback listener, it connected under a name that is not a loopback name - a DNS rebinding
// page (evil.example re-resolved to 127.0.0.1), whose Origin and Host agree. Requests without
// Origin (tools) pass.
bool SameOrigin(const http::request<http::string_body>& req, bool loopback_listener);

struct Reply {
  http::status status = http::status::ok;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
  std::string cache_control;
  bool allow_header = false;
};

/// A plain-text error reply, not cached.
Reply Error(http::status s, std::string text);

/// The reply to a complete request that is not a WebSocket upgrade: 405 for a method other than
/// GET/HEAD, 400 for a bad target, /api/info and /api/state from the backend, else a static file.
Reply Route(const http::request<http::string_body>& req, const WebSite& site);

}  // namespace hils::gateway::web
