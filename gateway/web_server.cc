#include "gateway/web_server.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange
#include <vector>

#include <fmt/format.h>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "gateway/web_http.h"

namespace hils::gateway {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace fs = std::filesystem;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using web::DecodePath;
using web::Error;
using web::Reply;
using web::SameOrigin;

namespace {

constexpr size_t kMaxQueuedReplies = 64;
constexpr const char* kServerName = "hils-gateway";

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::nanoseconds(static_cast<int64_t>(s * 1e9));
}

}  // namespace

class WebServer::Impl : public std::enable_shared_from_this<WebServer::Impl> {
 public:
  class HttpSession;
  class WsSession;

  Impl(asio::io_context& io, WebServerOptions options, WebBackend* backend)
      : opt_(std::move(options)), backend_(backend), acceptor_(io), accept_retry_(io) {
    try {
      const std::string host = opt_.address == "localhost" ? "127.0.0.1" : opt_.address;
      const tcp::endpoint ep(asio::ip::make_address(host), opt_.port);
      acceptor_.open(ep.protocol());
      acceptor_.set_option(tcp::acceptor::reuse_address(true));
      acceptor_.bind(ep);
      acceptor_.listen(asio::socket_base::max_listen_connections);
      port_ = acceptor_.local_endpoint().port();
      loopback_ = ep.address().is_loopback();
    } catch (const boost::system::system_error& e) {
      throw std::runtime_error(fmt::format("cannot listen for HTTP on {}:{}: {}", opt_.address,
                                           opt_.port, e.code().message()));
    }
    site_.web_root = opt_.web_root;
    site_.backend = backend_;
    if (!opt_.web_root.empty()) {
      std::error_code ec;
      site_.root = fs::weakly_canonical(fs::absolute(opt_.web_root), ec);
      if (ec) site_.root = fs::path(opt_.web_root);
    }
  }

  void Start() {
    running_ = true;
    Accept();
  }
  /// `notify` false: no events (the backend may be going away).
  void Stop(bool notify = true);
  uint16_t port() const { return port_; }
  bool has_front_end() const { return site_.HasFrontEnd(); }
  int ws_clients() const;
  void Broadcast(const WebFrame& frame);
  std::atomic<long> frames_dropped_{0}, frames_sent_{0};

  // Used by the sessions.
  Reply Route(const http::request<http::string_body>& req) const { return web::Route(req, site_); }
  bool running() const { return running_; }
  bool loopback() const { return loopback_; }
  const WebServerOptions& opt() const { return opt_; }
  WebBackend* backend() const { return backend_; }
  bool AdmitWs() const { return static_cast<int>(ws_.size()) < opt_.max_ws_clients; }
  void AddWs(std::shared_ptr<WsSession> s) { ws_.push_back(std::move(s)); }
  void RemoveWs(const WsSession* s) {
    ws_.erase(std::remove_if(ws_.begin(), ws_.end(), [s](const auto& p) { return p.get() == s; }),
              ws_.end());
  }
  void Event(std::string_view kind, const std::string& message) {
    if (!notify_) return;
    try {
      backend_->OnEvent(kind, message);
    } catch (...) {
    }
  }

 private:
  void Accept();

  WebServerOptions opt_;
  WebBackend* backend_;
  tcp::acceptor acceptor_;
  asio::steady_timer accept_retry_;  // after a failed accept (e.g. out of descriptors)
  uint16_t port_ = 0;
  bool loopback_ = false;  // listening on a loopback address
  web::WebSite site_;      // what the replies are made from
  bool running_ = false;
  bool notify_ = true;
  std::vector<std::shared_ptr<WsSession>> ws_;    // open and handshaking WebSocket clients
  std::vector<std::weak_ptr<HttpSession>> http_;  // live HTTP connections
};

// One HTTP/1.1 connection: requests in sequence (keep-alive), until an upgrade on /ws hands
// the socket to a WsSession.
class WebServer::Impl::HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(std::shared_ptr<Impl> srv, tcp::socket socket, std::string peer)
      : srv_(std::move(srv)), stream_(std::move(socket)), peer_(std::move(peer)) {}

  void Run() { Read(); }
  void Close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.socket().close(ec);
  }

 private:
  void Read() {
    if (!srv_->running()) return;
    parser_.emplace();
    web::LimitRequest(*parser_);
    stream_.expires_after(Seconds(srv_->opt().http_timeout_s));
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, size_t) {
                       try {
                         self->OnRead(ec);
                       } catch (const std::exception&) {
                         self->Close();
                       }
                     });
  }

  void OnRead(beast::error_code ec);

  template <class Body>
  void Send(http::response<Body>&& msg) {
    auto sp = std::make_shared<http::response<Body>>(std::move(msg));
    res_ = sp;
    const bool close = sp->need_eof();
    stream_.expires_after(Seconds(srv_->opt().http_timeout_s));
    http::async_write(stream_, *sp,
                      [self = shared_from_this(), close](beast::error_code ec, size_t) {
                        self->res_.reset();
                        if (ec || close) {
                          self->Close();
                          return;
                        }
                        self->Read();
                      });
  }

  void SendReply(const Reply& r, bool head, unsigned version, bool keep_alive) {
    auto fill = [&](auto& res) {
      res.set(http::field::server, kServerName);
      res.set(http::field::content_type, r.content_type);
      res.set("X-Content-Type-Options", "nosniff");
      if (!r.cache_control.empty()) res.set(http::field::cache_control, r.cache_control);
      if (r.allow_header) res.set(http::field::allow, "GET, HEAD");
      res.keep_alive(keep_alive);
    };
    if (head) {
      http::response<http::empty_body> res{r.status, version};
      fill(res);
      res.content_length(r.body.size());
      Send(std::move(res));
    } else {
      http::response<http::string_body> res{r.status, version};
      fill(res);
      res.body() = r.body;
      res.prepare_payload();
      Send(std::move(res));
    }
  }

  std::shared_ptr<Impl> srv_;
  beast::tcp_stream stream_;
  std::string peer_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<void> res_;
};

// One WebSocket client: a read loop for control messages, and a writer that sends queued
// replies first, then the latest state frame.
class WebServer::Impl::WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(std::shared_ptr<Impl> srv, tcp::socket socket, std::string peer, bool same_origin)
      : srv_(std::move(srv)),
        ws_(std::move(socket)),
        peer_(std::move(peer)),
        same_origin_(same_origin) {}

  void Start(const http::request<http::string_body>& req) {
    if (srv_->opt().ws_send_buffer_bytes > 0) {
      beast::error_code ec;
      beast::get_lowest_layer(ws_).socket().set_option(
          asio::socket_base::send_buffer_size(srv_->opt().ws_send_buffer_bytes), ec);
    }
    websocket::stream_base::timeout t{};
    t.handshake_timeout = Seconds(10.0);
    t.idle_timeout = Seconds(srv_->opt().idle_timeout_s);
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, kServerName); }));
    ws_.read_message_max(web::kMaxWsMessage);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (self->closed_) return;
      if (ec) {
        self->Close(fmt::format("handshake: {}", ec.message()));
        return;
      }
      self->accepted_ = true;
      self->srv_->Event("web-connect", fmt::format("{} (WebSocket, {} open)", self->peer_,
                                                   self->srv_->ws_clients()));
      self->Read();
      self->Write();
    });
  }

  bool open() const { return accepted_ && !closed_; }

  void Push(const WebFrame& frame) {
    if (!open()) return;
    if (writing_ && Clock::now() - write_started_ > Seconds(srv_->opt().write_timeout_s)) {
      Close(fmt::format("not reading: one frame pending for more than {} s",
                        srv_->opt().write_timeout_s));
      return;
    }
    if (pending_.head) ++srv_->frames_dropped_;
    pending_ = frame;
    Write();
  }

  void Close(const std::string& why) {
    if (closed_) return;
    closed_ = true;
    auto self = shared_from_this();  // RemoveWs may drop the server's reference
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
    srv_->RemoveWs(this);
    if (accepted_) srv_->Event("web-disconnect", fmt::format("{}: {}", peer_, why));
  }

 private:
  void Read() {
    ws_.async_read(rbuf_, [self = shared_from_this()](beast::error_code ec, size_t) {
      try {
        self->OnRead(ec);
      } catch (const std::exception& e) {
        self->Close(fmt::format("internal error: {}", e.what()));
      }
    });
  }

  void OnRead(beast::error_code ec) {
    if (closed_) return;
    if (ec) {
      Close(ec == websocket::error::closed ? "closed by client"
            : ec == beast::error::timeout  ? "no answer to pings (timeout)"
                                           : ec.message());
      return;
    }
    if (ws_.got_text()) {
      const std::string text = beast::buffers_to_string(rbuf_.data());
      std::string reply = srv_->backend()->OnMessage(text, peer_, same_origin_);
      if (!reply.empty()) {
        if (replies_.size() >= kMaxQueuedReplies) {
          Close("too many replies waiting (client not reading)");
          return;
        }
        replies_.push_back(std::move(reply));
      }
    }
    rbuf_.consume(rbuf_.size());
    Write();
    if (!closed_) Read();
  }

  void Write() {
    if (writing_ || !open()) return;
    bool state = false;
    if (!replies_.empty()) {
      out_ = std::move(replies_.front());
      replies_.pop_front();
    } else if (pending_.head) {
      out_ = *pending_.head;
      out_ += srv_->backend()->EventsJson(event_cursor_, pending_.events_end);
      out_ += '}';
      event_cursor_ = pending_.events_end;
      pending_ = WebFrame{};
      state = true;
    } else {
      return;
    }
    writing_ = true;
    write_started_ = Clock::now();
    ws_.text(true);
    ws_.async_write(asio::buffer(out_),
                    [self = shared_from_this(), state](beast::error_code ec, size_t) {
                      self->writing_ = false;
                      if (self->closed_) return;
                      if (ec) {
                        self->Close(ec.message());
                        return;
                      }
                      if (state) ++self->srv_->frames_sent_;
                      self->Write();
                    });
  }

  std::shared_ptr<Impl> srv_;
  websocket::stream<beast::tcp_stream> ws_;
  std::string peer_;
  bool same_origin_;
  beast::flat_buffer rbuf_;
  std::deque<std::string> replies_;
  WebFrame pending_;  // latest state frame not yet sent (head null = none)
  std::string out_;   // the message being written
  uint64_t event_cursor_ = 0;
  bool accepted_ = false, writing_ = false, closed_ = false;
  Clock::time_point write_started_;
};

void WebServer::Impl::HttpSession::OnRead(beast::error_code ec) {
  if (!srv_->running()) return;
  if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
      ec == asio::error::operation_aborted) {
    Close();
    return;
  }
  if (ec) {
    if (ec.category() == http::make_error_code(http::error::bad_method).category()) {
      const auto status = ec == http::error::body_limit ? http::status::payload_too_large
                          : ec == http::error::header_limit
                              ? http::status::request_header_fields_too_large
                              : http::status::bad_request;
      SendReply(Error(status, fmt::format("bad request: {}", ec.message())), false, 11, false);
      return;
    }
    Close();
    return;
  }
  http::request<http::string_body> req = parser_->release();
  const bool head = req.method() == http::verb::head;
  if (websocket::is_upgrade(req)) {
    const auto path = DecodePath(std::string_view(req.target().data(), req.target().size()));
    if (!path || *path != "/ws") {
      SendReply(Error(http::status::not_found, "WebSocket endpoint is /ws"), false, req.version(),
                false);
      return;
    }
    if (!srv_->AdmitWs()) {
      srv_->Event("web-refused", fmt::format("{}: {} web clients already connected (max)", peer_,
                                             srv_->opt().max_ws_clients));
      SendReply(
          Error(http::status::service_unavailable,
                fmt::format("{} web clients already connected (max)", srv_->opt().max_ws_clients)),
          false, req.version(), false);
      return;
    }
    auto ws = std::make_shared<WsSession>(srv_, stream_.release_socket(), peer_,
                                          SameOrigin(req, srv_->loopback()));
    srv_->AddWs(ws);
    ws->Start(req);
    return;
  }
  SendReply(srv_->Route(req), head, req.version(), req.keep_alive());
}

void WebServer::Impl::Accept() {
  acceptor_.async_accept([self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
    if (!self->running_) return;
    if (ec) {
      if (ec == asio::error::operation_aborted) return;
      // The pending connection stays in the backlog, so an immediate retry fails again at once
      // (EMFILE, ENFILE, ENOBUFS): try again shortly instead of spinning the event loop.
      self->accept_retry_.expires_after(std::chrono::milliseconds(100));
      self->accept_retry_.async_wait([self](beast::error_code wait_ec) {
        if (!wait_ec && self->running_) self->Accept();
      });
      return;
    }
    try {
      beast::error_code e2;
      const auto remote = socket.remote_endpoint(e2);
      const std::string peer =
          e2 ? std::string("?") : fmt::format("{}:{}", remote.address().to_string(), remote.port());
      auto& sessions = self->http_;
      sessions.erase(std::remove_if(sessions.begin(), sessions.end(),
                                    [](const auto& w) { return w.expired(); }),
                     sessions.end());
      if (static_cast<int>(sessions.size()) >= self->opt_.max_http_sessions) {
        self->Event("web-refused", fmt::format("{}: {} HTTP connections already open (max)", peer,
                                               self->opt_.max_http_sessions));
        socket.close(e2);
      } else {
        socket.set_option(tcp::no_delay(true), e2);
        auto s = std::make_shared<HttpSession>(self, std::move(socket), peer);
        sessions.push_back(s);
        s->Run();
      }
    } catch (const std::exception& e) {
      self->Event("error", fmt::format("web accept: {}", e.what()));
    }
    self->Accept();
  });
}

void WebServer::Impl::Stop(bool notify) {
  notify_ = notify && notify_;
  if (!running_ && !acceptor_.is_open()) return;
  running_ = false;
  beast::error_code ec;
  acceptor_.close(ec);
  accept_retry_.cancel();
  auto ws = ws_;  // Close() edits the list
  for (auto& s : ws) s->Close("gateway stopping");
  ws_.clear();
  for (auto& w : http_) {
    if (auto s = w.lock()) s->Close();
  }
  http_.clear();
}

int WebServer::Impl::ws_clients() const {
  return static_cast<int>(
      std::count_if(ws_.begin(), ws_.end(), [](const auto& s) { return s->open(); }));
}

void WebServer::Impl::Broadcast(const WebFrame& frame) {
  auto ws = ws_;  // Push() may close (and remove) a client
  for (auto& s : ws) s->Push(frame);
}

WebServer::WebServer(asio::io_context& io, WebServerOptions options, WebBackend* backend)
    : impl_(std::make_shared<Impl>(io, std::move(options), backend)) {}
WebServer::~WebServer() { impl_->Stop(false); }
void WebServer::Start() { impl_->Start(); }
void WebServer::Stop() { impl_->Stop(); }
uint16_t WebServer::port() const { return impl_->port(); }
bool WebServer::has_front_end() const { return impl_->has_front_end(); }
int WebServer::ws_clients() const { return impl_->ws_clients(); }
void WebServer::Broadcast(const WebFrame& frame) { impl_->Broadcast(frame); }
long WebServer::frames_dropped() const { return impl_->frames_dropped_; }
long WebServer::frames_sent() const { return impl_->frames_sent_; }

}  // namespace hils::gateway
