// What the live web view costs the gateway: the same realtime gateway (real plant of case 1-3 at
// 1 kHz, config/register_map.yaml) run twice in this process, first without the web view (the
// baseline), then with --http and 4 WebSocket clients taking every 25 Hz push. Measured in both:
// the gateway thread's CPU time per second of wall time, and the latency of FC04 reads of the
// 32 input registers by a libmodbus client polling every 10 ms (a PLC's cycle) meanwhile.
// Reported: both, and their ratio (with / without). Usage: web_bench [seconds per phase, 5]
#include <modbus.h>
#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <thread>
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "gateway/gateway.h"
#include "gateway/register_image.h"
#include "sim/plant.h"
#include "sim/scenario.h"

namespace {

namespace gw = hils::gateway;
namespace asio = boost::asio;
namespace beast = boost::beast;
using Clock = std::chrono::steady_clock;

double ThreadCpuS(pthread_t t) {
  clockid_t id;
  if (pthread_getcpuclockid(t, &id) != 0) return 0;
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

struct Phase {
  double cpu_per_s = 0;  // gateway thread CPU s per wall s
  double read_p50_ms = 0, read_p99_ms = 0;
  long reads = 0;
  double pushes_per_client_per_s = 0;
};

// A WebSocket client that takes every message until told to stop.
void WsReader(uint16_t port, const std::atomic<bool>& stop, std::atomic<long>* messages) {
  asio::io_context io;
  beast::websocket::stream<asio::ip::tcp::socket> ws(io);
  boost::system::error_code ec;
  beast::get_lowest_layer(ws).connect({asio::ip::make_address("127.0.0.1"), port}, ec);
  if (ec) return;
  ws.handshake("127.0.0.1", "/ws", ec);
  if (ec) return;
  beast::flat_buffer buf;
  while (!stop) {
    ws.read(buf, ec);
    if (ec) return;
    buf.consume(buf.size());
    ++*messages;
  }
  ws.close(beast::websocket::close_code::normal, ec);
}

Phase Run(const hils::sim::Scenario& sc, const hils::config::RegisterMap& map, bool web,
          double seconds) {
  gw::GatewayOptions o;
  o.map = map;
  o.port = 0;
  o.clock = gw::ClockMode::kRealtime;
  o.heartbeat_timeout_s = 0;
  if (web) {
    o.http_listen = "127.0.0.1:0";
    o.http_rate_hz = 25;
  }
  gw::Gateway g(o, hils::sim::MakePlant(sc));
  std::thread t([&] { g.Run(); });
  const pthread_t handle = t.native_handle();

  constexpr int kClients = 4;
  std::atomic<bool> stop{false};
  std::atomic<long> messages{0};
  std::vector<std::thread> readers;
  if (web) {
    for (int i = 0; i < kClients; ++i)
      readers.emplace_back(WsReader, g.http_port(), std::cref(stop), &messages);
  }
  modbus_t* ctx = modbus_new_tcp("127.0.0.1", g.port());
  modbus_set_response_timeout(ctx, 2, 0);
  Phase p;
  if (modbus_connect(ctx) == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // settle, clients connected
    const long m0 = messages;
    const double cpu0 = ThreadCpuS(handle);
    const auto t0 = Clock::now();
    std::vector<double> lat_ms;
    uint16_t regs[32];
    auto next = t0;
    while (Clock::now() - t0 < std::chrono::duration<double>(seconds)) {
      const auto a = Clock::now();
      if (modbus_read_input_registers(ctx, 0, 32, regs) == 32) {
        lat_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
      }
      next += std::chrono::milliseconds(10);
      std::this_thread::sleep_until(next);
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    p.cpu_per_s = (ThreadCpuS(handle) - cpu0) / wall;
    p.read_p50_ms = Percentile(lat_ms, 0.50);
    p.read_p99_ms = Percentile(lat_ms, 0.99);
    p.reads = static_cast<long>(lat_ms.size());
    p.pushes_per_client_per_s = static_cast<double>(messages - m0) / kClients / wall;
  }
  modbus_close(ctx);
  modbus_free(ctx);
  stop = true;
  g.Stop();
  t.join();
  for (auto& r : readers) r.join();
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  const std::string root = HILS_SOURCE_DIR;
  const auto sc = hils::sim::LoadScenario(root + "/config/scenarios/case_1-3.yaml");
  const auto map = gw::LoadGatewayMap(root + "/config/register_map.yaml");
  const Phase base = Run(sc, map, false, seconds);
  const Phase web = Run(sc, map, true, seconds);
  std::printf("web_bench: realtime gateway, case 1-3 plant at 1 kHz, %.0f s per phase\n", seconds);
  std::printf("  %-34s %12s %12s %8s\n", "", "no web view", "4 clients", "ratio");
  std::printf("  %-34s %12.3f %12.3f %8.2f\n", "gateway thread CPU [s per s]", base.cpu_per_s,
              web.cpu_per_s, base.cpu_per_s > 0 ? web.cpu_per_s / base.cpu_per_s : 0.0);
  std::printf("  %-34s %12.3f %12.3f %8.2f\n", "FC04 32 regs p50 [ms]", base.read_p50_ms,
              web.read_p50_ms, base.read_p50_ms > 0 ? web.read_p50_ms / base.read_p50_ms : 0.0);
  std::printf("  %-34s %12.3f %12.3f %8.2f\n", "FC04 32 regs p99 [ms]", base.read_p99_ms,
              web.read_p99_ms, base.read_p99_ms > 0 ? web.read_p99_ms / base.read_p99_ms : 0.0);
  std::printf("  %-34s %12ld %12ld\n", "reads", base.reads, web.reads);
  std::printf("  %-34s %12s %12.1f\n", "state messages per client [1/s]", "-",
              web.pushes_per_client_per_s);
  return 0;
}
