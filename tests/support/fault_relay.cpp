// The fault relay: one thread, poll() on every socket, and a queue of
// units with the times they are due, so that delays and stalls keep the
// order of a TCP stream.
#include "fault_relay.hpp"

#include <poll.h>

#include <chrono>
#include <algorithm>
#include <deque>
#include <optional>
#include <random>

#include "loopback_port.hpp"

namespace midhmi::test {
namespace {

using Clock = std::chrono::steady_clock;
using Bytes = std::vector<std::uint8_t>;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool send_all(int fd, const std::uint8_t* p, std::size_t n) {
  for (std::size_t done = 0; done < n;) {
    const ssize_t k = ::send(fd, p + done, n - done, MSG_NOSIGNAL);
    if (k <= 0) return false;
    done += std::size_t(k);
  }
  return true;
}

struct Due {
  double at_s;  // from the first unit
  Bytes bytes;
};

}  // namespace

FaultRelay::FaultRelay(Protocol protocol, int to_port, std::vector<Fault> schedule, std::uint64_t seed)
    : protocol_(protocol), to_port_(to_port), schedule_(std::move(schedule)), seed_(seed) {
  listener_ = ::socket(AF_INET, protocol == Protocol::tcp ? SOCK_STREAM : SOCK_DGRAM, 0);
  port_ = bind_loopback(listener_);
  if (protocol == Protocol::tcp) ::listen(listener_, 4);
  thread_ = std::thread([this] { run(); });
}

FaultRelay::~FaultRelay() { stop(); }

void FaultRelay::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (listener_ >= 0) ::close(listener_);
  listener_ = -1;
}

std::vector<std::uint8_t> FaultRelay::captured() const {
  std::lock_guard lock(mutex_);
  return captured_;
}

RelayCounts FaultRelay::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

void FaultRelay::run() {
  if (protocol_ == Protocol::tcp) run_tcp();
  else run_udp();
}

namespace {

// The faults of `schedule` in force at `t`.
template <class F>
void in_force(const std::vector<Fault>& schedule, double t, F&& f) {
  for (const Fault& x : schedule)
    if (t >= x.at_s && t < x.at_s + x.for_s) f(x);
}

}  // namespace

// Units from the sender get a due time (delays, stalls) and may be dropped,
// corrupted or duplicated; they leave in order once due.
void FaultRelay::run_tcp() {
  std::mt19937_64 rng(seed_);
  std::uniform_real_distribution<double> u(0, 1);
  int in = -1, out = -1;
  bool started = false;
  Clock::time_point t0;
  std::deque<Due> queue;
  double refused_until = -1;
  std::vector<bool> disconnected(schedule_.size(), false);
  const auto close_both = [&] {
    if (in >= 0) ::close(in);
    if (out >= 0) ::close(out);
    in = out = -1;
    queue.clear();
  };
  std::uint8_t buf[65536];
  while (!stop_) {
    const double t = started ? seconds_since(t0) : 0;
    // A disconnect begins: both sides see the link end.
    for (std::size_t i = 0; i < schedule_.size(); ++i) {
      const Fault& f = schedule_[i];
      if (started && f.kind == Fault::Kind::disconnect && !disconnected[i] && t >= f.at_s) {
        disconnected[i] = true;
        refused_until = f.at_s + f.for_s;
        if (in >= 0) {
          close_both();
          std::lock_guard lock(mutex_);
          ++counts_.disconnects;
        }
      }
    }
    pollfd p[3] = {{listener_, POLLIN, 0}, {in, POLLIN, 0}, {out, POLLIN, 0}};
    int wait_ms = 10;
    if (!queue.empty()) wait_ms = std::clamp(int((queue.front().at_s - t) * 1000), 0, 10);
    ::poll(p, 3, wait_ms);
    if (p[0].revents & POLLIN) {
      const int c = ::accept(listener_, nullptr, nullptr);
      if (c >= 0 && (in >= 0 || (started && seconds_since(t0) < refused_until))) {
        ::close(c);  // one sender at a time; none while disconnected
      } else if (c >= 0) {
        in = c;
        {
          // Counted before the relay connects on, so a receiver that has
          // accepted that connection always sees it counted.
          std::lock_guard lock(mutex_);
          ++counts_.connections;
        }
        out = connect_loopback(to_port_, 200);
      }
    }
    if (in >= 0 && (p[1].revents & (POLLIN | POLLHUP | POLLERR))) {
      const ssize_t n = ::recv(in, buf, sizeof buf, 0);
      if (n <= 0) {  // the sender closed: what is due still goes, then the receiver sees the end
        for (const Due& d : queue) send_all(out, d.bytes.data(), d.bytes.size());
        close_both();
        continue;
      }
      if (!started) started = true, t0 = Clock::now();
      const double now = seconds_since(t0);
      Bytes unit(buf, buf + n);
      {
        std::lock_guard lock(mutex_);
        captured_.insert(captured_.end(), unit.begin(), unit.end());
        ++counts_.units;
      }
      double due = now;
      bool drop = false, twice = false;
      in_force(schedule_, now, [&](const Fault& f) {
        switch (f.kind) {
          case Fault::Kind::drop: drop = drop || u(rng) < f.rate; break;
          case Fault::Kind::delay: due = std::max(due, now + f.delay_s); break;
          case Fault::Kind::duplicate: twice = twice || u(rng) < f.rate; break;
          case Fault::Kind::corrupt:
            if (u(rng) < f.rate) {
              unit[std::size_t(rng() % unit.size())] ^= std::uint8_t(1u << (rng() % 8));
              std::lock_guard lock(mutex_);
              ++counts_.corrupted;
            }
            break;
          case Fault::Kind::stall: due = std::max(due, f.at_s + f.for_s); break;
          case Fault::Kind::reorder:
          case Fault::Kind::disconnect: break;
        }
      });
      if (!queue.empty()) due = std::max(due, queue.back().at_s);  // a byte stream keeps its order
      std::lock_guard lock(mutex_);
      if (drop) {
        ++counts_.dropped;
      } else {
        if (due > now) ++counts_.delayed;
        if (twice) ++counts_.duplicated, queue.push_back(Due{due, unit});
        queue.push_back(Due{due, std::move(unit)});
      }
    }
    if (out >= 0 && (p[2].revents & (POLLIN | POLLHUP | POLLERR))) {  // the receiver's side: its challenge, its replies
      const ssize_t n = ::recv(out, buf, sizeof buf, 0);
      if (n <= 0) close_both();
      else send_all(in, buf, std::size_t(n));
    }
    const double now = started ? seconds_since(t0) : 0;
    while (!queue.empty() && queue.front().at_s <= now && out >= 0) {
      send_all(out, queue.front().bytes.data(), queue.front().bytes.size());
      queue.pop_front();
    }
  }
  close_both();
}

void FaultRelay::run_udp() {
  std::mt19937_64 rng(seed_);
  std::uniform_real_distribution<double> u(0, 1);
  const int out = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(std::uint16_t(to_port_));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const auto send_to = [&](const Bytes& b) {
    ::sendto(out, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  };
  bool started = false;
  Clock::time_point t0;
  std::deque<Due> queue;  // datagrams that are delayed, in due order
  std::optional<Bytes> held;  // a datagram held back to be sent after the next one
  std::uint8_t buf[65536];
  while (!stop_) {
    const double t = started ? seconds_since(t0) : 0;
    pollfd p{listener_, POLLIN, 0};
    int wait_ms = 10;
    if (!queue.empty()) wait_ms = std::clamp(int((queue.front().at_s - t) * 1000), 0, 10);
    if (::poll(&p, 1, wait_ms) > 0 && (p.revents & POLLIN)) {
      const ssize_t n = ::recv(listener_, buf, sizeof buf, 0);
      if (n > 0) {
        if (!started) started = true, t0 = Clock::now();
        const double now = seconds_since(t0);
        Bytes d(buf, buf + n);
        bool drop = false, twice = false, reorder = false;
        double due = now;
        std::lock_guard lock(mutex_);
        captured_.insert(captured_.end(), d.begin(), d.end());
        ++counts_.units;
        in_force(schedule_, now, [&](const Fault& f) {
          switch (f.kind) {
            case Fault::Kind::drop: drop = drop || u(rng) < f.rate; break;
            case Fault::Kind::delay: due = std::max(due, now + f.delay_s); break;
            case Fault::Kind::duplicate: twice = twice || u(rng) < f.rate; break;
            case Fault::Kind::reorder: reorder = true; break;
            case Fault::Kind::corrupt:
              if (u(rng) < f.rate) {
                d[std::size_t(rng() % d.size())] ^= std::uint8_t(1u << (rng() % 8));
                ++counts_.corrupted;
              }
              break;
            case Fault::Kind::stall: due = std::max(due, f.at_s + f.for_s); break;
            case Fault::Kind::disconnect: break;
          }
        });
        if (drop) {
          ++counts_.dropped;
        } else if (reorder && !held) {
          held = std::move(d);
          ++counts_.reordered;
        } else {
          if (due > now) ++counts_.delayed;
          std::vector<Bytes> go{std::move(d)};
          if (twice) go.push_back(go.front()), ++counts_.duplicated;
          if (held) go.push_back(std::move(*held)), held.reset();
          for (Bytes& b : go) {
            auto at = queue.end();
            while (at != queue.begin() && std::prev(at)->at_s > due) --at;
            queue.insert(at, Due{due, std::move(b)});
          }
        }
      }
    }
    const double now = started ? seconds_since(t0) : 0;
    while (!queue.empty() && queue.front().at_s <= now) {
      send_to(queue.front().bytes);
      queue.pop_front();
    }
  }
  ::close(out);
}

}  // namespace midhmi::test
