// TCP sources and sinks: tcp:// connects (and reconnects), tcp-listen://
// accepts, within the bounds of byte_stream.hpp.
#include "tcp_streams.hpp"

#include <poll.h>
#include <sys/socket.h>

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <deque>
#include <thread>
#include <vector>

#include "midhmi/core/error.hpp"
#include "outgoing_queue.hpp"
#include "posix_socket.hpp"
#include "tcp_connector.hpp"

namespace midhmi::transport::detail {
namespace {

using std::chrono::milliseconds;

// Unacknowledged commands for this long end a connection (a client that vanished).
constexpr milliseconds kSendTimeout{10000};

milliseconds idle_limit(const Endpoint& e) { return milliseconds(std::llround(e.idle_s * 1000)); }

// Time left until `deadline`, at most `cap`, never negative; rounded up, so
// that a wait for it does not end just before the deadline.
milliseconds until(Clock::time_point deadline, milliseconds cap) {
  const auto left = std::chrono::ceil<milliseconds>(deadline - Clock::now());
  return std::clamp(left, milliseconds(0), cap);
}

// The idle limit `idle` (0: none) of a connection last heard from at
// `last_rx`: true when its silence has reached the limit and it must close;
// otherwise `timeout` is cut to end at the limit, so that it closes on time.
bool idle_expired(Clock::time_point last_rx, milliseconds idle, milliseconds& timeout) {
  if (idle.count() <= 0) return false;
  if (Clock::now() - last_rx >= idle) return true;
  timeout = std::min(timeout, until(last_rx + idle, timeout));
  return false;
}

class TcpClientSource final : public ByteSource {
 public:
  explicit TcpClientSource(const Endpoint& e) : e_(e), idle_(idle_limit(e)), conn_(e, milliseconds(0)) { conn_.ensure(milliseconds(0)); }

  std::size_t read(std::span<std::uint8_t> b, milliseconds timeout) override {
    if (!conn_.ensure(timeout)) {
      if (timeout.count() > 0) std::this_thread::sleep_for(until(conn_.next_attempt(), timeout));
      return 0;
    }
    if (conn_.connects() != seen_connects_) {  // a new connection: its silence counts from now
      seen_connects_ = conn_.connects();
      last_rx_ = conn_.connected_at();
    }
    if (idle_expired(last_rx_, idle_, timeout)) {
      conn_.drop();
      ++counters_.idle_closed;
      return 0;
    }
    if (!readable(conn_.fd(), timeout)) return 0;
    const ssize_t n = ::recv(conn_.fd(), b.data(), b.size(), 0);
    if (n <= 0) {  // the peer closed or the link broke (keepalive): reconnect on a later read
      conn_.drop();
      return 0;
    }
    last_rx_ = Clock::now();
    return std::size_t(n);
  }
  bool connected() const noexcept override { return conn_.connected(); }
  long reconnects() const noexcept override { return conn_.connects() > 0 ? conn_.connects() - 1 : 0; }
  const std::string& name() const noexcept override { return e_.url; }
  void close_connection() override {
    if (!conn_.connected()) return;
    conn_.drop();
    ++counters_.closed_by_request;
  }
  LinkCounters link_counters() const noexcept override { return counters_; }
  bool reply(std::span<const std::uint8_t> bytes) override { return conn_.connected() && send_all(conn_.fd(), bytes); }

 private:
  Endpoint e_;
  milliseconds idle_;
  TcpConnector conn_;
  long seen_connects_ = 0;
  Clock::time_point last_rx_{};
  LinkCounters counters_;
};

// Serves one client at a time and keeps up to `pending` more waiting (in
// arrival order); further ones, and those from outside the allow-list, are
// closed at once and counted. A read that ends a connection returns with
// connected() false, so that the reader sees every link end; the next read
// serves the next waiting client.
class TcpListenSource final : public ByteSource {
 public:
  explicit TcpListenSource(const Endpoint& e) : e_(e), idle_(idle_limit(e)), listener_(tcp_listen(e)) {}

  std::size_t read(std::span<std::uint8_t> b, milliseconds timeout) override {
    accept_waiting();
    if (!client_ && !waiting_.empty()) {
      serve_next();
      return 0;
    }
    if (!client_) {
      if (readable(listener_.get(), timeout)) accept_waiting();
      if (!waiting_.empty()) serve_next();
      return 0;
    }
    if (idle_expired(last_rx_, idle_, timeout)) {
      client_.reset();
      ++counters_.idle_closed;
      return 0;
    }
    pollfd p[2] = {{client_.get(), POLLIN, 0}, {listener_.get(), POLLIN, 0}};
    if (::poll(p, 2, int(timeout.count())) <= 0) return 0;
    if (p[1].revents & POLLIN) accept_waiting();
    if (!(p[0].revents & (POLLIN | POLLHUP | POLLERR))) return 0;
    const ssize_t n = ::recv(client_.get(), b.data(), b.size(), 0);
    if (n <= 0) {
      client_.reset();
      return 0;
    }
    last_rx_ = Clock::now();
    return std::size_t(n);
  }
  bool connected() const noexcept override { return bool(client_); }
  long reconnects() const noexcept override { return served_ > 0 ? served_ - 1 : 0; }
  const std::string& name() const noexcept override { return e_.url; }
  void close_connection() override {
    if (!client_) return;
    client_.reset();
    ++counters_.closed_by_request;
  }
  LinkCounters link_counters() const noexcept override { return counters_; }
  bool reply(std::span<const std::uint8_t> bytes) override { return client_ && send_all(client_.get(), bytes); }

 private:
  void accept_waiting() {
    std::uint32_t peer = 0;
    for (Fd c; (c = accept_one(listener_.get(), peer));) {
      if (!e_.allows(peer)) {
        ++counters_.refused_sources;
      } else if (waiting_.size() >= std::size_t(e_.pending) + (client_ ? 0 : 1)) {
        ++counters_.refused_connections;
      } else {
        waiting_.push_back(std::move(c));
      }
    }
  }
  void serve_next() {
    client_ = std::move(waiting_.front());
    waiting_.pop_front();
    tune_tcp(client_.get());
    ++served_;
    last_rx_ = Clock::now();
  }

  Endpoint e_;
  milliseconds idle_;
  Fd listener_, client_;
  std::deque<Fd> waiting_;
  long served_ = 0;
  Clock::time_point last_rx_{};
  LinkCounters counters_;
};

// Reads and forgets what a sink's peer sent and nobody read: a socket closed
// with unread bytes ends in a reset, which makes the peer's kernel drop what
// it had received and not yet handed on (the last commands).
void discard_unread(int fd) {
  std::uint8_t buffer[4096];
  while (::recv(fd, buffer, sizeof buffer, MSG_DONTWAIT) > 0) {
  }
}

// A sink connection's session (SinkOptions::sessions): its peer's greeting
// as it comes in, then the framing of every message for it.
struct Greeting {
  enum class State { ready, waiting, refused };
  std::unique_ptr<ConnectionSession> session;  // null: the endpoint has no sessions
  std::vector<std::uint8_t> bytes;             // of the greeting, so far
  Clock::time_point since{};                   // when the connection began
  bool done = false;

  explicit Greeting(const SinkOptions& o) : session(o.sessions ? o.sessions() : nullptr), since(Clock::now()), done(!session) {}

  // Reads what the peer sent of its greeting, waiting up to `wait`; refused
  // when the peer closed, sent a greeting the session refuses, or took longer than `timeout`.
  State poll(int fd, milliseconds wait, milliseconds timeout) {
    if (done) return State::ready;
    const std::size_t need = session->greeting_size();
    const auto deadline = std::min(Clock::now() + wait, since + timeout);
    for (;;) {
      if (readable(fd, until(deadline, wait))) {
        std::uint8_t buffer[256];
        const ssize_t n = ::recv(fd, buffer, std::min(sizeof buffer, need - bytes.size()), MSG_DONTWAIT);
        if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) return State::refused;
        if (n > 0) bytes.insert(bytes.end(), buffer, buffer + n);
        if (bytes.size() == need) {
          if (!session->accept_greeting(bytes).empty()) return State::refused;
          done = true;
          return State::ready;
        }
      }
      if (Clock::now() >= since + timeout) return State::refused;
      if (Clock::now() >= deadline) return State::waiting;
    }
  }
  std::span<const std::uint8_t> frame(std::span<const std::uint8_t> message) { return session ? session->frame(message) : message; }
};

// One client's connection and what waits for it.
struct Client {
  Fd fd;
  OutgoingQueue queue;
  Greeting greeting;
};

// Sends one message to a client: whole or not at all. False when the connection failed.
bool deliver(int fd, OutgoingQueue& queue, std::size_t queue_limit, std::span<const std::uint8_t> b, long& dropped_bytes,
             long& dropped_messages) {
  if (queue_limit == 0) return send_all(fd, b);
  switch (queue.write(fd, b)) {
    case OutgoingQueue::Result::sent:
    case OutgoingQueue::Result::queued: return true;
    case OutgoingQueue::Result::dropped:
      dropped_bytes += long(b.size());
      ++dropped_messages;
      return true;
    case OutgoingQueue::Result::broken: return false;
  }
  return false;
}

class TcpClientSink final : public ByteSink {
 public:
  TcpClientSink(const Endpoint& e, const SinkOptions& o, std::size_t queue)
      : e_(e), options_(o), queue_(queue), conn_(e, kSendTimeout, queue > 0), pending_(queue), greeting_(SinkOptions{}) {
    if (options_.sessions) early_.reserve(queue_);  // what waits for a greeting never allocates
  }
  ~TcpClientSink() override {
    if (conn_.connected()) discard_unread(conn_.fd());
  }

  void write(std::span<const std::uint8_t> b) override {
    // A sink that must not wait does not wait for a connection, or a greeting, either.
    const milliseconds wait = queue_ > 0 ? milliseconds(0) : milliseconds(1000);
    const bool had = conn_.connected();
    if (conn_.ensure(wait) && !had) {
      pending_.clear();
      greeting_ = Greeting(options_);
    }
    if (conn_.connected() && !greeting_.done) {
      const Greeting::State g = greeting_.poll(conn_.fd(), wait, options_.greeting_timeout);
      if (g == Greeting::State::refused) {
        conn_.drop();
        ++counters_.refused_greetings;
        drop_early();
      } else if (g == Greeting::State::waiting) {
        hold_early(b);  // the receiver is there and about to say its session: what comes meanwhile waits for it
        return;
      } else if (!send_early()) {
        return;
      }
    }
    if (!conn_.connected()) {
      dropped_ += long(b.size());
      ++dropped_messages_;
      return;
    }
    b = greeting_.frame(b);
    if (!deliver(conn_.fd(), pending_, queue_, b, dropped_, dropped_messages_)) {
      conn_.drop();
      pending_.clear();
      dropped_ += long(b.size());
      ++dropped_messages_;
    }
  }
  long dropped_bytes() const noexcept override { return dropped_; }
  long dropped_messages() const noexcept override { return dropped_messages_; }
  const std::string& name() const noexcept override { return e_.url; }
  bool flush(std::chrono::milliseconds timeout) override {
    if (pending_.queued() == 0) return true;
    if (conn_.connected() && pending_.drain(conn_.fd(), std::chrono::steady_clock::now() + timeout)) return true;
    dropped_ += long(pending_.queued());
    ++dropped_messages_;  // at least one message did not reach the client
    pending_.clear();
    return false;
  }
  LinkCounters link_counters() const noexcept override { return counters_; }

 private:
  // Messages written while a connection's greeting is on its way wait, up to
  // the queue's bytes, and go out framed once the session is known; what
  // does not fit is dropped and counted (a sink without a queue waited for
  // the greeting already: it drops, and its writer may try again).
  void hold_early(std::span<const std::uint8_t> b) {
    if (early_.size() + b.size() > queue_) {
      dropped_ += long(b.size());
      ++dropped_messages_;
      return;
    }
    early_.insert(early_.end(), b.begin(), b.end());
    early_sizes_.push_back(b.size());
  }
  void drop_early() {
    dropped_ += long(early_.size());
    dropped_messages_ += long(early_sizes_.size());
    early_.clear();
    early_sizes_.clear();
  }
  // False when the connection failed on the way.
  bool send_early() {
    std::size_t at = 0;
    for (std::size_t k = 0; k < early_sizes_.size(); ++k) {
      const auto m = greeting_.frame(std::span(early_).subspan(at, early_sizes_[k]));
      at += early_sizes_[k];
      if (!deliver(conn_.fd(), pending_, queue_, m, dropped_, dropped_messages_)) {
        conn_.drop();
        pending_.clear();
        early_.erase(early_.begin(), early_.begin() + std::ptrdiff_t(at));
        early_sizes_.erase(early_sizes_.begin(), early_sizes_.begin() + std::ptrdiff_t(k + 1));
        drop_early();
        return false;
      }
    }
    early_.clear();
    early_sizes_.clear();
    return true;
  }

  Endpoint e_;
  SinkOptions options_;
  std::size_t queue_;
  TcpConnector conn_;
  OutgoingQueue pending_;  // what waits for the present connection
  Greeting greeting_;      // of the present connection
  std::vector<std::uint8_t> early_;        // messages waiting for the greeting, back to back
  std::vector<std::size_t> early_sizes_;   // their sizes
  long dropped_ = 0, dropped_messages_ = 0;
  LinkCounters counters_;
};

// Sends every message to each connected client (up to `clients` of them);
// new clients are accepted on each write.
class TcpListenSink final : public ByteSink {
 public:
  TcpListenSink(const Endpoint& e, const SinkOptions& o, std::size_t queue) : e_(e), options_(o), queue_(queue), listener_(tcp_listen(e)) {}
  ~TcpListenSink() override {
    for (Client& c : clients_) discard_unread(c.fd.get());
  }

  void write(std::span<const std::uint8_t> b) override {
    std::uint32_t peer = 0;
    for (Fd c; (c = accept_one(listener_.get(), peer));) {
      if (!e_.allows(peer)) {
        ++counters_.refused_sources;
      } else if (clients_.size() >= std::size_t(e_.clients)) {
        ++counters_.refused_connections;
      } else {
        tune_tcp(c.get(), kSendTimeout);
        if (queue_ > 0) bound_send_buffer(c.get());
        clients_.push_back(Client{std::move(c), OutgoingQueue(queue_), Greeting(options_)});
      }
    }
    // Clients still greeting are sent nothing (and miss nothing: their session has not begun).
    for (std::size_t i = 0; i < clients_.size();) {
      const Greeting::State g = clients_[i].greeting.poll(clients_[i].fd.get(), milliseconds(0), options_.greeting_timeout);
      if (g == Greeting::State::refused) {
        clients_.erase(clients_.begin() + std::ptrdiff_t(i));
        ++counters_.refused_greetings;
      } else {
        ++i;
      }
    }
    if (std::none_of(clients_.begin(), clients_.end(), [](const Client& c) { return c.greeting.done; })) {
      dropped_ += long(b.size());
      ++dropped_messages_;
    }
    for (std::size_t i = 0; i < clients_.size();) {
      if (!clients_[i].greeting.done) {
        ++i;
        continue;
      }
      if (deliver(clients_[i].fd.get(), clients_[i].queue, queue_, clients_[i].greeting.frame(b), dropped_, dropped_messages_)) {
        ++i;
      } else {  // gone: this client missed the message
        clients_.erase(clients_.begin() + std::ptrdiff_t(i));
        dropped_ += long(b.size());
        ++dropped_messages_;
      }
    }
  }
  long dropped_bytes() const noexcept override { return dropped_; }
  long dropped_messages() const noexcept override { return dropped_messages_; }
  const std::string& name() const noexcept override { return e_.url; }
  LinkCounters link_counters() const noexcept override { return counters_; }
  bool flush(std::chrono::milliseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    bool all = true;
    for (Client& c : clients_) {
      if (c.queue.queued() == 0 || c.queue.drain(c.fd.get(), deadline)) continue;
      dropped_ += long(c.queue.queued());
      ++dropped_messages_;  // at least one message did not reach this client
      c.queue.clear();
      all = false;
    }
    return all;
  }

 private:
  Endpoint e_;
  SinkOptions options_;
  std::size_t queue_;
  Fd listener_;
  std::vector<Client> clients_;
  long dropped_ = 0, dropped_messages_ = 0;
  LinkCounters counters_;
};

}  // namespace

std::unique_ptr<ByteSource> make_tcp_source(const Endpoint& e) {
  if (e.kind == Endpoint::Kind::tcp_listen) return std::make_unique<TcpListenSource>(e);
  return std::make_unique<TcpClientSource>(e);
}

std::unique_ptr<ByteSink> make_tcp_sink(const Endpoint& e, const SinkOptions& options, std::size_t queue) {
  if (e.kind == Endpoint::Kind::tcp_listen) return std::make_unique<TcpListenSink>(e, options, queue);
  return std::make_unique<TcpClientSink>(e, options, queue);
}

}  // namespace midhmi::transport::detail
