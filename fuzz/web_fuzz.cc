// Fuzz target: the live web view's request handling (gateway/web_http.h, gateway/web_state.h) on
// the bytes a browser or a tool sends, without sockets. The first byte holds flags (bit 0: the
// web root has a front end, bit 1: the listener is on loopback, bit 2: --http-control). The rest
// is an HTTP/1.1 byte stream, parsed with the session's limits request after request (keep-alive)
// and answered by web::Route; a WebSocket upgrade to /ws gets the origin check, and whatever
// follows it is that client's text messages (NUL-separated), each handled as a control message
// against a register image of config/register_map.yaml.
// Checked beyond "no crash": no reply ever carries the file that a symlink in the web root points
// to outside it, a refused write leaves the image as it was, and every ack is JSON.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <boost/asio/buffer.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include "config/loader/json_reader.h"
#include "gateway/register_image.h"
#include "gateway/web_http.h"
#include "gateway/web_state.h"

namespace {

namespace fs = std::filesystem;
namespace http = boost::beast::http;
using hils::gateway::RegisterImage;

constexpr std::string_view kSecret = "SECRET-OUTSIDE-THE-WEB-ROOT";

class FakeBackend : public hils::gateway::WebBackend {
 public:
  std::string InfoJson() override { return R"({"scenario":"fuzz"})"; }
  std::string StateJson() override { return R"({"type":"state","events":[]})"; }
  std::string EventsJson(uint64_t, uint64_t) override { return "[]"; }
  std::string OnMessage(std::string_view, const std::string&, bool) override { return ""; }
  void OnEvent(std::string_view, const std::string&) override {}
};

void Write(const fs::path& p, std::string_view text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// Two web roots under one temporary folder: "site" with a front end (index.html, a module, a
// subfolder, and a symlink to a file outside the root), "bare" without index.html.
const fs::path& Folder() {
  static const fs::path dir = [] {
    std::string tmpl = (fs::temp_directory_path() / "hils-web-fuzz-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) std::abort();
    const fs::path d(tmpl);
    Write(d / "secret.txt", kSecret);
    Write(d / "site/index.html", "<!doctype html><title>fuzz</title>");
    Write(d / "site/assets/main.js", "console.log(1);");
    Write(d / "site/assets/style.css", "body{}");
    fs::create_symlink(d / "secret.txt", d / "site/leak.txt");
    fs::create_directories(d / "bare");
    return d;
  }();
  return dir;
}

// One image for the whole run (a copy per input costs 2.4 MB of tables): writes persist, as
// from message to message in the gateway.
RegisterImage& Image() {
  static RegisterImage image(
      hils::gateway::LoadGatewayMap(std::string(HILS_SOURCE_DIR) + "/config/register_map.yaml"));
  return image;
}

void Check(bool ok) {
  if (!ok) std::abort();
}

// The control messages after an upgrade: NUL-separated texts.
void Messages(std::string_view rest, bool same_origin, bool control) {
  static const std::vector<int> controls = hils::gateway::OperatorControls(Image().map());
  RegisterImage& image = Image();
  while (!rest.empty()) {
    const size_t cut = rest.find('\0');
    const std::string_view text = rest.substr(0, cut);
    rest = cut == std::string_view::npos ? std::string_view() : rest.substr(cut + 1);
    std::vector<double> before;
    for (int e = 0; e < static_cast<int>(image.map().entries.size()); ++e) {
      before.push_back(image.GetSi(e));
    }
    const auto r =
        hils::gateway::HandleControlMessage(text, "fuzz:1", same_origin, control, controls, image);
    Check(hils::config::ParseJson(r.reply).has_value());
    Check(r.written == (r.reply.find(R"("ok":true)") != std::string::npos));
    if (!r.written) {
      for (int e = 0; e < static_cast<int>(before.size()); ++e) {
        const double now = image.GetSi(e);
        Check(now == before[e] || (now != now && before[e] != before[e]));  // NaN stays NaN
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t flags = data[0];
  static FakeBackend backend;
  hils::gateway::web::WebSite site;
  site.web_root = (Folder() / (flags & 1 ? "site" : "bare")).string();
  site.root = fs::weakly_canonical(site.web_root);
  site.backend = &backend;
  const bool loopback = flags & 2, control = flags & 4;

  std::string_view stream(reinterpret_cast<const char*>(data + 1), size - 1);
  for (int requests = 0; requests < 16 && !stream.empty(); ++requests) {
    http::request_parser<http::string_body> parser;
    hils::gateway::web::LimitRequest(parser);
    parser.eager(true);
    boost::beast::error_code ec;
    size_t used = 0;
    while (!parser.is_done()) {
      const size_t n =
          parser.put(boost::asio::buffer(stream.data() + used, stream.size() - used), ec);
      used += n;
      if (ec == http::error::need_more) ec = {};
      if (ec) break;
      if (n == 0) {  // every byte there is was given (an empty buffer may not say need_more)
        parser.put_eof(ec);  // the client has closed
        break;
      }
    }
    if (ec || !parser.is_done()) return 0;  // 400 / 413 / 431 and the connection closes
    stream.remove_prefix(used);
    http::request<http::string_body> req = parser.release();
    if (boost::beast::websocket::is_upgrade(req)) {
      const auto path = hils::gateway::web::DecodePath(
          std::string_view(req.target().data(), req.target().size()));
      if (!path || *path != "/ws") return 0;
      Messages(stream, hils::gateway::web::SameOrigin(req, loopback), control);
      return 0;
    }
    const auto reply = hils::gateway::web::Route(req, site);
    Check(reply.body.find(kSecret) == std::string::npos);
    if (!req.keep_alive()) return 0;
  }
  return 0;
}
