// Endpoints under load and faults, on the loopback: listeners on the
// loopback unless told otherwise, allow-lists, bounded accepts, silent
// connections, and sinks that never wait for a slow client.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <thread>

#include "midhmi/core/error.hpp"
#include "midhmi/transport/byte_stream.hpp"
#include "loopback_port.hpp"
#include "midhmi_test.hpp"

namespace midhmi::transport {
namespace {

using namespace std::chrono_literals;

using test::free_port;

sockaddr_in address(const char* ip, int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(std::uint16_t(port));
  ::inet_pton(AF_INET, ip, &a.sin_addr);
  return a;
}

// Whether a fresh socket can bind `ip`:`port` (no SO_REUSEADDR): false
// when another socket holds that address or the wildcard.
bool can_bind(const char* ip, int port, int type) {
  const int s = ::socket(AF_INET, type, 0);
  const sockaddr_in a = address(ip, port);
  const bool ok = ::bind(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

// A TCP client socket, from `from` (any loopback address) to 127.0.0.1:port; -1 if it cannot connect.
int connect_from(const char* from, int port, int rcvbuf = 0) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  if (rcvbuf > 0) ::setsockopt(s, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  const sockaddr_in local = address(from, 0), remote = address("127.0.0.1", port);
  if (::bind(s, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0 ||
      ::connect(s, reinterpret_cast<const sockaddr*>(&remote), sizeof remote) != 0) {
    ::close(s);
    return -1;
  }
  return s;
}

std::string read_some(ByteSource& s, std::chrono::milliseconds within = 1000ms) {
  std::uint8_t buf[4096];
  const auto end = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < end) {
    const std::size_t n = s.read(buf, 20ms);
    if (n > 0) return std::string(reinterpret_cast<char*>(buf), n);
  }
  return "";
}

// Everything readable now on a socket; "" at its end, and `closed` set.
std::string drain(int fd, bool* closed = nullptr) {
  std::string out;
  char buf[65536];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) break;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) {
      if (closed) *closed = true;
      break;
    }
    out.append(buf, std::size_t(n));
  }
  return out;
}

TEST(Endpoint, AnEmptyHostIsTheLoopbackAndOptionsAreChecked) {
  const Endpoint e = Endpoint::parse("tcp-listen://:7000?allow=10.1.0.0/16,127.0.0.1&pending=2&idle=1.5");
  EXPECT_EQ(e.host, "");
  EXPECT_EQ(e.resolved_host(), "127.0.0.1");
  EXPECT_EQ(e.port, 7000);
  EXPECT_EQ(e.pending, 2);
  EXPECT_EQ(e.idle_s, 1.5);
  ASSERT_EQ(e.allow.size(), 2u);
  EXPECT_TRUE(e.allows(0x0A01FF07));   // 10.1.255.7
  EXPECT_FALSE(e.allows(0x0A02FF07));  // 10.2.255.7
  EXPECT_TRUE(e.allows(0x7F000001));
  EXPECT_FALSE(e.allows(0x7F000002));
  EXPECT_TRUE(Endpoint::parse("udp://*:1").allows(0x01020304));  // no list: any source
  EXPECT_EQ(Endpoint::parse("udp://*:1").resolved_host(), "0.0.0.0");
  EXPECT_EQ(Endpoint::parse("tcp://:9?queue=4096").queue, 4096u);
  EXPECT_EQ(Endpoint::parse("tcp-listen://0.0.0.0:9?clients=8").clients, 8);
  EXPECT_EQ(Endpoint::parse("serial:///dev/ttyUSB0?baud=115200").baud, 115200);
  for (const char* bad : {"tcp-listen://:1?allow=10.0.0.300", "tcp-listen://:1?allow=10.0.0.0/33", "udp://:1?pending=2",
                          "tcp://:1?allow=127.0.0.1", "tcp-listen://:1?pending=-1", "tcp-listen://:1?idle=x", "tcp-listen://:1?idle",
                          "tcp-listen://:1?speed=3", "udp://:1?queue=10", "serial:///dev/x?allow=1.2.3.4", "tcp://:1?clients=2"}) {
    try {
      Endpoint::parse(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("endpoint '") + bad + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(Listeners, BindToTheLoopbackUnlessAnAddressSaysOtherwise) {
  const int tcp = free_port(), udp = free_port(SOCK_DGRAM);
  {
    auto l = open_source(Endpoint::parse("tcp-listen://:" + std::to_string(tcp)));
    auto u = open_source(Endpoint::parse("udp://:" + std::to_string(udp)));
    // Bound to 127.0.0.1 only: another loopback address with the same port is free.
    EXPECT_TRUE(can_bind("127.0.0.2", tcp, SOCK_STREAM));
    EXPECT_TRUE(can_bind("127.0.0.2", udp, SOCK_DGRAM));
    EXPECT_FALSE(can_bind("127.0.0.1", tcp, SOCK_STREAM));
  }
  {
    auto l = open_source(Endpoint::parse("tcp-listen://0.0.0.0:" + std::to_string(tcp)));
    auto u = open_source(Endpoint::parse("udp://*:" + std::to_string(udp)));
    EXPECT_FALSE(can_bind("127.0.0.2", tcp, SOCK_STREAM));  // every interface is taken
    EXPECT_FALSE(can_bind("127.0.0.2", udp, SOCK_DGRAM));
    const int c = connect_from("127.0.0.1", tcp);  // explicit addresses still work
    EXPECT_GE(c, 0);
    ::close(c);
  }
}

TEST(AllowList, UdpDatagramsFromOtherSourcesAreDroppedAndCounted) {
  const int port = free_port(SOCK_DGRAM);
  auto rx = open_source(Endpoint::parse("udp://127.0.0.1:" + std::to_string(port) + "?allow=127.0.0.1"));
  EXPECT_TRUE(rx->datagrams());
  const auto send_from = [&](const char* from, const std::string& text) {
    const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
    const sockaddr_in local = address(from, 0), to = address("127.0.0.1", port);
    ::bind(s, reinterpret_cast<const sockaddr*>(&local), sizeof local);
    ::sendto(s, text.data(), text.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    ::close(s);
  };
  send_from("127.0.0.2", "intruder");
  send_from("127.0.0.1", "operator");
  std::string got;
  for (int i = 0; i < 10 && got.empty(); ++i) got = read_some(*rx, 100ms);
  EXPECT_EQ(got, "operator");
  EXPECT_EQ(rx->link_counters().refused_sources, 1);
}

TEST(AllowList, TcpConnectionsFromOtherSourcesAreClosedAndCounted) {
  const int port = free_port();
  auto src = open_source(Endpoint::parse("tcp-listen://127.0.0.1:" + std::to_string(port) + "?allow=127.0.0.1/32"));
  const int intruder = connect_from("127.0.0.2", port), op = connect_from("127.0.0.1", port);
  ASSERT_GE(intruder, 0);
  ASSERT_GE(op, 0);
  ASSERT_EQ(::send(intruder, "x", 1, MSG_NOSIGNAL), 1);
  ASSERT_EQ(::send(op, "ok", 2, MSG_NOSIGNAL), 2);
  EXPECT_EQ(read_some(*src), "ok");
  EXPECT_EQ(src->link_counters().refused_sources, 1);
  bool closed = false;
  for (int i = 0; i < 50 && !closed; ++i) {
    drain(intruder, &closed);
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(closed);  // the intruder's connection was closed
  ::close(intruder);
  ::close(op);
}

TEST(BoundedAccepts, OneClientIsServedAFewWaitAndTheRestAreRefused) {
  const int port = free_port();
  auto src = open_source(Endpoint::parse("tcp-listen://:" + std::to_string(port) + "?pending=2"));
  std::vector<int> clients;
  for (int k = 0; k < 6; ++k) {
    clients.push_back(connect_from("127.0.0.1", port));
    ASSERT_GE(clients.back(), 0);
    const std::string text = std::to_string(k);
    ASSERT_EQ(::send(clients.back(), text.data(), 1, MSG_NOSIGNAL), 1);
  }
  EXPECT_EQ(read_some(*src), "0");  // the first comes first
  EXPECT_EQ(src->link_counters().refused_connections, 3);  // 1 served + 2 waiting
  EXPECT_EQ(src->reconnects(), 0);
  // When the served client leaves, the read that notices it ends the link;
  // the next one serves the next waiting client.
  ::close(clients[0]);
  std::uint8_t buf[16];
  for (int i = 0; i < 50 && src->connected(); ++i) src->read(buf, 20ms);
  EXPECT_FALSE(src->connected());
  EXPECT_EQ(read_some(*src), "1");
  EXPECT_EQ(src->reconnects(), 1);
  src->close_connection();  // e.g. a client whose frames do not verify
  EXPECT_FALSE(src->connected());
  EXPECT_EQ(read_some(*src), "2");
  EXPECT_EQ(src->link_counters().closed_by_request, 1);
  for (int c : clients) ::close(c);
}

TEST(IdleConnections, ASilentClientIsClosedAndTheNextOneServed) {
  const int port = free_port();
  auto src = open_source(Endpoint::parse("tcp-listen://:" + std::to_string(port) + "?idle=0.2"));
  const int silent = connect_from("127.0.0.1", port), next = connect_from("127.0.0.1", port);
  ASSERT_EQ(::send(next, "n", 1, MSG_NOSIGNAL), 1);
  std::uint8_t buf[16];
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 100 && !src->connected(); ++i) src->read(buf, 20ms);
  ASSERT_TRUE(src->connected());
  for (int i = 0; i < 100 && src->connected(); ++i) EXPECT_EQ(src->read(buf, 20ms), 0u);  // the silent one
  EXPECT_FALSE(src->connected());
  EXPECT_GE(std::chrono::steady_clock::now() - start, 200ms);
  EXPECT_EQ(src->link_counters().idle_closed, 1);
  EXPECT_EQ(read_some(*src), "n");
  ::close(silent);
  ::close(next);
}

TEST(IdleConnections, AClientSourceReconnectsAfterSilence) {
  const int port = free_port();
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  const sockaddr_in a = address("127.0.0.1", port);
  ASSERT_EQ(::bind(listener, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(listener, 4), 0);
  auto src = open_source(Endpoint::parse("tcp://127.0.0.1:" + std::to_string(port) + "?idle=0.2"));
  std::uint8_t buf[16];
  for (int i = 0; i < 100 && !src->connected(); ++i) src->read(buf, 20ms);
  ASSERT_TRUE(src->connected());
  const int first = ::accept(listener, nullptr, nullptr);  // a server that never sends (half-open, or stalled)
  for (int i = 0; i < 100 && src->connected(); ++i) src->read(buf, 20ms);
  EXPECT_EQ(src->link_counters().idle_closed, 1);
  for (int i = 0; i < 100 && !src->connected(); ++i) src->read(buf, 20ms);
  EXPECT_TRUE(src->connected());
  EXPECT_EQ(src->reconnects(), 1);
  const int second = ::accept(listener, nullptr, nullptr);
  ASSERT_EQ(::send(second, "s", 1, MSG_NOSIGNAL), 1);
  EXPECT_EQ(read_some(*src), "s");
  ::close(first);
  ::close(second);
  ::close(listener);
}

// Lines "000123 xxxx...\n" of 500 bytes.
std::string message(int k) {
  std::string m = std::to_string(1000000 + k).substr(1) + " ";
  m.resize(499, 'x');
  return m + "\n";
}

// The whole lines of a text, checked to be messages in increasing order.
std::vector<int> whole_messages(const std::string& text) {
  std::vector<int> seen;
  std::size_t at = 0;
  for (std::size_t end; (end = text.find('\n', at)) != std::string::npos; at = end + 1) {
    const std::string line = text.substr(at, end + 1 - at);
    const int k = std::stoi(line.substr(0, 6));
    EXPECT_EQ(line, message(k)) << "a message arrived cut or mixed";
    if (!seen.empty()) {
      EXPECT_GT(k, seen.back());
    }
    seen.push_back(k);
  }
  return seen;
}

TEST(SlowConsumers, ACommandsSinkNeverWaitsForAClientThatDoesNotRead) {
  const int port = free_port();
  SinkOptions queue;
  queue.queue_bytes = 16384;
  auto sink = open_sink(Endpoint::parse("tcp-listen://:" + std::to_string(port)), queue);
  const int stalled = connect_from("127.0.0.1", port, 4096), reader = connect_from("127.0.0.1", port);
  ASSERT_GE(stalled, 0);
  ASSERT_GE(reader, 0);
  std::string got;
  const int n = 2000;  // 1 MB, far more than the stalled client's buffers and queue
  for (int k = 0; k < n; ++k) {
    const std::string m = message(k);
    sink->write(std::span(reinterpret_cast<const std::uint8_t*>(m.data()), m.size()));
    got += drain(reader);  // loopback delivers within send(): a reader that keeps up loses nothing
  }
  EXPECT_EQ(whole_messages(got).size(), std::size_t(n));
  const long dropped = sink->dropped_messages();
  EXPECT_EQ(sink->dropped_bytes(), dropped * 500);
  sink.reset();  // closes: the stalled client can read what the kernel holds for it, then the end
  std::string late;
  bool closed = false;
  for (int i = 0; i < 200 && !closed; ++i) {
    late += drain(stalled, &closed);
    if (!closed) std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(closed);
  // What it got is whole messages, in order, with gaps; what it missed is counted.
  const std::vector<int> slow = whole_messages(late);
  ASSERT_FALSE(slow.empty());
  EXPECT_LT(slow.size(), std::size_t(n) / 4);
  EXPECT_LE(long(slow.size()) + dropped, n);
  EXPECT_GE(long(slow.size()) + dropped, n - 16384 / 500 - 2);  // the rest waits in its queue (and one part-sent)
  ::close(stalled);
  ::close(reader);
}

TEST(SlowConsumers, AClientSinkWithAQueueDropsInsteadOfWaiting) {
  const int port = free_port();
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  const sockaddr_in a = address("127.0.0.1", port);
  const int small = 4096;
  ::setsockopt(listener, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);  // inherited by the accepted connection
  ASSERT_EQ(::bind(listener, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(listener, 4), 0);
  auto sink = open_sink(Endpoint::parse("tcp://127.0.0.1:" + std::to_string(port) + "?queue=8192"));
  const std::string m = message(1);
  const auto bytes = std::span(reinterpret_cast<const std::uint8_t*>(m.data()), m.size());
  for (int i = 0; i < 100 && sink->dropped_messages() == i; ++i) {  // until connected: earlier writes drop
    sink->write(bytes);
    std::this_thread::sleep_for(10ms);
  }
  const int peer = ::accept(listener, nullptr, nullptr);  // and never reads
  const long before = sink->dropped_messages();
  for (int k = 0; k < 2000; ++k) sink->write(bytes);
  EXPECT_GT(sink->dropped_messages() - before, 1000);
  ::close(peer);
  ::close(listener);
}

}  // namespace
}  // namespace midhmi::transport
