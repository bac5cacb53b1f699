// The fault relay of the tests does what its schedule says (so that the
// fault tests test serve, not the relay): UDP drops at the rate asked,
// duplicates and reorders; TCP keeps the byte order through a stall, and a
// disconnect ends both sides and lets the sender in again after it.
#include "fault_relay.hpp"

#include <gtest/gtest.h>

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <numeric>
#include <thread>

#include "loopback_port.hpp"

namespace midhmi::test {
namespace {

using Clock = std::chrono::steady_clock;

int udp_bound(int& port) {
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  port = bind_loopback(s);
  return s;
}

void send_to(int s, int port, std::uint32_t k) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(std::uint16_t(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::sendto(s, &k, sizeof k, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
}

// Sends 0 .. n-1 through `relay_port`, paced so that no socket buffer
// overflows, and returns what reaches `rx` (read meanwhile, until 300 ms of quiet).
std::vector<std::uint32_t> through(int rx, int relay_port, std::uint32_t n) {
  std::vector<std::uint32_t> got;
  std::thread reader([&] {
    for (pollfd p{rx, POLLIN, 0}; ::poll(&p, 1, 300) > 0;) {
      std::uint32_t k = 0;
      if (::recv(rx, &k, sizeof k, 0) == ssize_t(sizeof k)) got.push_back(k);
    }
  });
  const int tx = ::socket(AF_INET, SOCK_DGRAM, 0);
  for (std::uint32_t k = 0; k < n; ++k) {
    send_to(tx, relay_port, k);
    if (k % 10 == 9) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  reader.join();
  ::close(tx);
  return got;
}

TEST(FaultRelay, UdpDropsAtTheRateAskedDuplicatesAndReorders) {
  int target = 0;
  const int rx = udp_bound(target);
  {
    FaultRelay drop(FaultRelay::Protocol::udp, target, {Fault{.kind = Fault::Kind::drop, .at_s = 0, .for_s = 60, .rate = 0.3}});
    const auto got = through(rx, drop.port(), 2000);
    EXPECT_EQ(drop.counts().units, 2000);
    EXPECT_EQ(long(got.size()) + drop.counts().dropped, 2000);
    EXPECT_NEAR(double(drop.counts().dropped) / 2000, 0.3, 0.05);
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));  // dropping does not reorder
  }
  {
    FaultRelay twice(FaultRelay::Protocol::udp, target, {Fault{.kind = Fault::Kind::duplicate, .at_s = 0, .for_s = 60, .rate = 1}});
    const auto got = through(rx, twice.port(), 50);
    ASSERT_EQ(got.size(), 100u);
    for (std::uint32_t k = 0; k < 50; ++k) EXPECT_EQ(std::count(got.begin(), got.end(), k), 2) << k;
  }
  {
    FaultRelay swap(FaultRelay::Protocol::udp, target, {Fault{.kind = Fault::Kind::reorder, .at_s = 0, .for_s = 60}});
    EXPECT_EQ(through(rx, swap.port(), 6), (std::vector<std::uint32_t>{1, 0, 3, 2, 5, 4}));  // each held back and sent after the next
  }
  ::close(rx);
}

TEST(FaultRelay, TcpKeepsTheOrderThroughAStallAndADisconnectEndsBothSides) {
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  const int target = bind_loopback(listener);
  ::listen(listener, 4);
  FaultRelay relay(FaultRelay::Protocol::tcp, target,
                   {Fault{.kind = Fault::Kind::stall, .at_s = 0.1, .for_s = 0.3}, Fault{.kind = Fault::Kind::disconnect, .at_s = 0.8, .for_s = 0.3}});
  const int tx = connect_loopback(relay.port(), 100);
  ASSERT_GE(tx, 0);
  const int rx = ::accept(listener, nullptr, nullptr);
  ASSERT_GE(rx, 0);
  const auto t0 = Clock::now();
  std::vector<std::uint8_t> got;
  Clock::time_point first_after_stall{};
  std::thread reader([&] {
    std::uint8_t b[256];
    for (ssize_t n; (n = ::recv(rx, b, sizeof b, 0)) > 0;) {
      for (ssize_t i = 0; i < n; ++i)
        if (b[i] == 20 && first_after_stall == Clock::time_point{}) first_after_stall = Clock::now();
      got.insert(got.end(), b, b + n);
    }
  });
  for (std::uint8_t k = 0; k < 60; ++k) {  // one byte every 10 ms: 0.6 s
    ::send(tx, &k, 1, MSG_NOSIGNAL);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(400));  // past the disconnect at 0.8 s
  reader.join();  // the relay closed the receiver's side
  std::vector<std::uint8_t> all(60);
  std::iota(all.begin(), all.end(), std::uint8_t{0});
  EXPECT_EQ(got, all);  // whole and in order, the stalled bytes after the stall
  EXPECT_GE(first_after_stall - t0, std::chrono::milliseconds(350));
  std::uint8_t x = 0;
  EXPECT_LE(::recv(tx, &x, 1, 0), 0);  // the sender's side ended too
  EXPECT_EQ(relay.counts().disconnects, 1);
  // After the disconnect's time (to 1.1 s) the sender gets in again, to a new connection of the receiver.
  std::this_thread::sleep_until(t0 + std::chrono::milliseconds(1300));
  const int again = connect_loopback(relay.port(), 100);
  ASSERT_GE(again, 0);
  pollfd p{listener, POLLIN, 0};
  ASSERT_GT(::poll(&p, 1, 5000), 0) << "the relay did not connect on";
  const int rx2 = ::accept(listener, nullptr, nullptr);
  EXPECT_GE(rx2, 0);
  EXPECT_EQ(relay.counts().connections, 2);
  relay.stop();
  for (int fd : {tx, rx, again, rx2, listener}) ::close(fd);
}

}  // namespace
}  // namespace midhmi::test
