#include "gateway/allow_list.h"

#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

namespace hils::gateway {
namespace {

namespace ip = boost::asio::ip;

ip::address Unmapped(const ip::address& a) {
  if (a.is_v6() && a.to_v6().is_v4_mapped()) return ip::make_address_v4(ip::v4_mapped, a.to_v6());
  return a;
}

// The first `bits` bits of a and b agree (same family).
bool SamePrefix(const ip::address& a, const ip::address& b, int bits) {
  if (a.is_v4() != b.is_v4()) return false;
  if (a.is_v4()) {
    const uint32_t mask = bits == 0 ? 0u : ~0u << (32 - bits);
    return (a.to_v4().to_uint() & mask) == (b.to_v4().to_uint() & mask);
  }
  const auto x = a.to_v6().to_bytes(), y = b.to_v6().to_bytes();
  for (int i = 0; i < 16 && bits > 0; ++i, bits -= 8) {
    const uint8_t mask = bits >= 8 ? 0xFF : static_cast<uint8_t>(0xFF << (8 - bits));
    if ((x[i] & mask) != (y[i] & mask)) return false;
  }
  return true;
}

}  // namespace

AllowList::AllowList(const std::vector<std::string>& entries) {
  for (const std::string& e : entries) {
    const auto slash = e.find('/');
    const std::string addr = e.substr(0, slash);
    boost::system::error_code ec;
    const ip::address a = ip::make_address(addr, ec);
    if (ec) {
      throw std::invalid_argument(fmt::format(
          "--allow: \"{}\" is not an IP address or CIDR block (e.g. 192.168.0.10, 10.0.0.0/8, "
          "::1); host names are not taken",
          e));
    }
    const int max_bits = a.is_v4() ? 32 : 128;
    int bits = max_bits;
    if (slash != std::string::npos) {
      const std::string p = e.substr(slash + 1);
      char* end = nullptr;
      const long v = std::strtol(p.c_str(), &end, 10);
      if (p.empty() || *end != '\0' || v < 0 || v > max_bits) {
        throw std::invalid_argument(
            fmt::format("--allow: \"{}\": prefix length must be 0..{}", e, max_bits));
      }
      bits = static_cast<int>(v);
    }
    blocks_.push_back({Unmapped(a), bits});
  }
}

bool AllowList::Allows(const ip::address& a0) const {
  if (blocks_.empty()) return true;
  const ip::address a = Unmapped(a0);
  for (const Block& b : blocks_) {
    if (SamePrefix(a, b.network, b.prefix_bits)) return true;
  }
  return false;
}

bool IsLoopback(const ip::address& a) { return Unmapped(a).is_loopback(); }

}  // namespace hils::gateway
