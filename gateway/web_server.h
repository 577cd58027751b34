// The live web view's transport (docs/web_view.md): HTTP/1.1 static files and /api/*, and
// WebSocket clients on /ws, served with Boost.Beast on the gateway's own io_context (one
// thread, so nothing here locks). The gateway supplies the JSON through WebBackend.
//
// Per WebSocket client: control replies queue in order; state frames do not queue - a new push
// replaces a frame not yet sent, so a slow browser only skips frames and never holds up the
// loop, the other web clients or the Modbus clients. A client whose write has been pending for
// write_timeout_s, or that answers no ping for idle_timeout_s, is dropped.
//
// Static files: GET/HEAD only (405 otherwise), the target is percent-decoded and must stay
// inside web_root (any ".." segment, a backslash or NUL -> 400; bad escapes -> 400; missing
// -> 404). Without web_root/index.html, "/" is a built-in page saying the front end is not
// built; /api/* still work.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace boost::asio {
class io_context;
}

namespace hils::gateway {

/// What the server needs from the gateway (all calls on the event-loop thread).
class WebBackend {
 public:
  virtual ~WebBackend() = default;
  /// Body of GET /api/info.
  virtual std::string InfoJson() = 0;
  /// Body of GET /api/state: a complete state message (with the recent events).
  virtual std::string StateJson() = 0;
  /// The events array of a state message: events [from, to) still kept.
  virtual std::string EventsJson(uint64_t from, uint64_t to) = 0;
  /// A text message from a WebSocket client; returns the reply ("" = none). `same_origin` is
  /// false when the browser page that opened the socket came from another site.
  virtual std::string OnMessage(std::string_view text, const std::string& peer,
                                bool same_origin) = 0;
  /// Connections opened, closed and refused (kind "web-connect", "web-disconnect",
  /// "web-refused").
  virtual void OnEvent(std::string_view kind, const std::string& message) = 0;
};

struct WebServerOptions {
  std::string address = "127.0.0.1";
  uint16_t port = 0;     // 0 = ephemeral (see port())
  std::string web_root;  // built front end; empty or without index.html = built-in page
  int max_ws_clients = 8;
  int max_http_sessions = 32;
  double http_timeout_s = 30.0;   // a request not complete in this time closes the connection
  double idle_timeout_s = 30.0;   // WebSocket: no data (nor pong to our pings) for this long
  double write_timeout_s = 10.0;  // WebSocket: one frame pending this long drops the client
  // WebSocket socket send buffer (SO_SNDBUF; the kernel doubles it). Fixed rather than
  // autotuned (up to MBs), so a slow browser is never shown frames seconds old: once ~this much
  // is unsent, newer frames replace the pending one instead.
  int ws_send_buffer_bytes = 32 * 1024;
};

/// One state push: the head of the message and the events it covers (up to, not including,
/// events_end; each client gets the ones it has not seen yet).
struct WebFrame {
  std::shared_ptr<const std::string> head;
  uint64_t events_end = 0;
};

class WebServer {
 public:
  /// Binds and listens (throws std::runtime_error naming the address if it cannot).
  WebServer(boost::asio::io_context& io, WebServerOptions options, WebBackend* backend);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// Starts accepting. Connections wait in the backlog until then.
  void Start();
  /// Closes the listener and every connection.
  void Stop();
  uint16_t port() const;
  /// True when web_root/index.html exists (else "/" is the built-in page).
  bool has_front_end() const;
  /// Open WebSocket clients.
  int ws_clients() const;
  /// Hands `frame` to every WebSocket client (replacing any frame still unsent).
  void Broadcast(const WebFrame& frame);
  /// State frames replaced before they were sent, in total.
  long frames_dropped() const;
  /// State frames written to clients, in total.
  long frames_sent() const;

 private:
  class Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace hils::gateway
