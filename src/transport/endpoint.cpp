#include "midhmi/transport/endpoint.hpp"

#include <arpa/inet.h>

#include <charconv>
#include <cmath>

#include "midhmi/core/error.hpp"

namespace midhmi::transport {
namespace {

[[noreturn]] void bad(const std::string& url, const std::string& what) {
  throw ConfigError("endpoint '" + url + "': " + what +
                    " (expected tcp://host:port, tcp-listen://host:port, udp://host:port, serial:///dev/tty...?baud=N or file:///path)");
}

template <class T>
T number(const std::string& url, const std::string& text, const char* what) {
  T v{};
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size() || text.empty()) bad(url, std::string("'") + text + "' is not a " + what);
  return v;
}

AddressRange address_range(const std::string& url, const std::string& text) {
  const auto slash = text.find('/');
  const std::string address = text.substr(0, slash);
  in_addr a{};
  if (::inet_pton(AF_INET, address.c_str(), &a) != 1) bad(url, "allow: '" + address + "' is not an IPv4 address");
  AddressRange r;
  r.network = ntohl(a.s_addr);
  if (slash != std::string::npos) {
    r.prefix_bits = number<int>(url, text.substr(slash + 1), "prefix length");
    if (r.prefix_bits < 0 || r.prefix_bits > 32) bad(url, "allow: prefix /" + std::to_string(r.prefix_bits) + " is not 0..32");
  }
  return r;
}

// The options after '?': which ones a scheme takes is checked here.
void parse_options(Endpoint& e, const std::string& url, const std::string& query) {
  std::size_t at = 0;
  while (at <= query.size()) {
    const std::size_t amp = std::min(query.find('&', at), query.size());
    const std::string opt = query.substr(at, amp - at);
    at = amp + 1;
    const auto eq = opt.find('=');
    if (eq == std::string::npos) bad(url, "option '" + opt + "' has no value (NAME=VALUE)");
    const std::string name = opt.substr(0, eq), value = opt.substr(eq + 1);
    const auto takes = [&](std::initializer_list<Endpoint::Kind> kinds) {
      for (auto k : kinds)
        if (e.kind == k) return;
      bad(url, "unknown option '" + opt + "' for this scheme");
    };
    using K = Endpoint::Kind;
    if (name == "baud") {
      takes({K::serial});
      e.baud = number<int>(url, value, "baud rate");
    } else if (name == "allow") {
      takes({K::tcp_listen, K::udp});
      std::size_t from = 0;
      while (from <= value.size()) {
        const std::size_t comma = std::min(value.find(',', from), value.size());
        e.allow.push_back(address_range(url, value.substr(from, comma - from)));
        from = comma + 1;
      }
    } else if (name == "pending") {
      takes({K::tcp_listen});
      e.pending = number<int>(url, value, "count");
      if (e.pending < 0 || e.pending > 1024) bad(url, "pending must be 0..1024");
    } else if (name == "clients") {
      takes({K::tcp_listen});
      e.clients = number<int>(url, value, "count");
      if (e.clients < 1 || e.clients > 1024) bad(url, "clients must be 1..1024");
    } else if (name == "idle") {
      takes({K::tcp, K::tcp_listen});
      e.idle_s = number<double>(url, value, "number of seconds");
      if (!(e.idle_s >= 0) || !std::isfinite(e.idle_s)) bad(url, "idle must be 0 or a positive number of seconds");
    } else if (name == "queue") {
      takes({K::tcp, K::tcp_listen});
      e.queue = number<std::size_t>(url, value, "byte count");
    } else {
      bad(url, "unknown option '" + opt + "'");
    }
    if (amp == query.size()) break;
  }
}

}  // namespace

bool AddressRange::contains(std::uint32_t address) const noexcept {
  if (prefix_bits <= 0) return true;
  const std::uint32_t mask = prefix_bits >= 32 ? 0xFFFFFFFFu : ~(0xFFFFFFFFu >> prefix_bits);
  return (address & mask) == (network & mask);
}

bool Endpoint::allows(std::uint32_t address) const noexcept {
  if (allow.empty()) return true;
  for (const auto& r : allow)
    if (r.contains(address)) return true;
  return false;
}

std::string Endpoint::resolved_host() const {
  if (host.empty()) return "127.0.0.1";
  if (host == "*") return "0.0.0.0";
  return host;
}

Endpoint Endpoint::parse(const std::string& url) {
  Endpoint e;
  e.url = url;
  const auto sep = url.find("://");
  if (sep == std::string::npos) bad(url, "no scheme");
  const std::string scheme = url.substr(0, sep);
  std::string rest = url.substr(sep + 3);
  if (scheme == "tcp" || scheme == "tcp-listen" || scheme == "udp" || scheme == "serial") {
    e.kind = scheme == "tcp" ? Kind::tcp : scheme == "udp" ? Kind::udp : scheme == "serial" ? Kind::serial : Kind::tcp_listen;
    const auto q = rest.find('?');
    if (q != std::string::npos) {
      parse_options(e, url, rest.substr(q + 1));
      rest.resize(q);
    }
    if (e.kind == Kind::serial) {
      e.path = rest;
      if (e.path.empty()) bad(url, "needs a device path");
      return e;
    }
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos) bad(url, "needs host:port (or :port for the loopback)");
    e.host = rest.substr(0, colon);
    e.port = number<int>(url, rest.substr(colon + 1), "port");
    if (e.port < 0 || e.port > 65535) bad(url, "port out of range");
    return e;
  }
  if (scheme == "file") {
    e.kind = Kind::file;
    e.path = rest;
    if (e.path.empty()) bad(url, "needs a path");
    return e;
  }
  bad(url, "unknown scheme '" + scheme + "'");
}

}  // namespace midhmi::transport
