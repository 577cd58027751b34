// Which client addresses the gateway serves: --allow's IP addresses and CIDR blocks
// ("127.0.0.1", "10.0.0.0/8", "::1", "fd00::/8"). Anything else is refused when the list is
// parsed, with a message naming the entry, so a typo never refuses every client in silence.
#pragma once

#include <string>
#include <vector>

#include <boost/asio/ip/address.hpp>

namespace hils::gateway {

class AllowList {
 public:
  /// Empty: every address. Throws std::invalid_argument for an entry that is not an IP address
  /// or a CIDR block (host names are refused: a name resolves differently over time).
  explicit AllowList(const std::vector<std::string>& entries = {});
  bool empty() const { return blocks_.empty(); }
  /// IPv4-mapped IPv6 addresses (::ffff:a.b.c.d) match as their IPv4 address.
  bool Allows(const boost::asio::ip::address& a) const;

 private:
  struct Block {
    boost::asio::ip::address network;
    int prefix_bits = 0;
  };
  std::vector<Block> blocks_;
};

/// True for 127.0.0.0/8 and ::1 (and their IPv4-mapped forms).
bool IsLoopback(const boost::asio::ip::address& a);

}  // namespace hils::gateway
