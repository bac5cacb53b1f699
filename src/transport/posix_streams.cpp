// Byte streams over UDP, serial ports and files; the TCP ones are in
// tcp_streams.cpp.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <vector>

#include "midhmi/core/error.hpp"
#include "midhmi/transport/byte_stream.hpp"
#include "posix_socket.hpp"
#include "queued_file_sink.hpp"
#include "tcp_streams.hpp"

namespace midhmi::transport {
namespace {

using detail::Fd;
using detail::os_error;
using detail::readable;
using detail::resolve;

// One datagram per read; datagrams from outside the allow-list are dropped
// and counted. The socket is drained a batch at a time (recvmmsg), so that
// a flood costs one system call per batch instead of two per datagram.
class UdpSource final : public ByteSource {
 public:
  explicit UdpSource(const Endpoint& e)
      : e_(e), s_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)), storage_(kBatch * kMaxDatagram) {
    if (!s_) throw Error(os_error("endpoint '" + e.url + "': socket"));
    const int one = 1, big = 4 << 20;
    ::setsockopt(s_.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    ::setsockopt(s_.get(), SOL_SOCKET, SO_RCVBUF, &big, sizeof big);  // 2 kHz x 64 channels of bursts
    const sockaddr_in a = resolve(e);
    if (::bind(s_.get(), reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
      throw Error(os_error("endpoint '" + e.url + "': cannot bind"));
    for (std::size_t k = 0; k < kBatch; ++k) {
      iov_[k] = iovec{storage_.data() + k * kMaxDatagram, kMaxDatagram};
      msgs_[k].msg_hdr.msg_iov = &iov_[k];
      msgs_[k].msg_hdr.msg_iovlen = 1;
      msgs_[k].msg_hdr.msg_name = &from_[k];
    }
  }
  std::size_t read(std::span<std::uint8_t> b, std::chrono::milliseconds timeout) override {
    if (next_ == count_ && !receive(MSG_DONTWAIT)) {
      if (!readable(s_.get(), timeout) || !receive(MSG_DONTWAIT)) return 0;
    }
    while (next_ < count_) {
      const std::size_t k = next_++;
      if (!e_.allows(ntohl(from_[k].sin_addr.s_addr))) {
        ++counters_.refused_sources;
        continue;
      }
      const std::size_t n = std::min<std::size_t>(msgs_[k].msg_len, b.size());
      std::copy_n(storage_.data() + k * kMaxDatagram, n, b.data());
      return n;
    }
    return 0;
  }
  bool connected() const noexcept override { return true; }
  const std::string& name() const noexcept override { return e_.url; }
  bool datagrams() const noexcept override { return true; }
  LinkCounters link_counters() const noexcept override { return counters_; }

 private:
  static constexpr std::size_t kBatch = 8, kMaxDatagram = 65536;  // 512 KiB, allocated once

  // Takes what the socket holds, up to a batch; false when it held nothing.
  bool receive(int flags) {
    for (std::size_t k = 0; k < kBatch; ++k) msgs_[k].msg_hdr.msg_namelen = sizeof from_[k];
    const int n = ::recvmmsg(s_.get(), msgs_, unsigned(kBatch), flags, nullptr);
    count_ = n > 0 ? std::size_t(n) : 0;
    next_ = 0;
    return count_ > 0;
  }

  Endpoint e_;
  Fd s_;
  std::vector<std::uint8_t> storage_;  // kBatch datagrams of at most kMaxDatagram bytes
  iovec iov_[kBatch]{};
  mmsghdr msgs_[kBatch]{};
  sockaddr_in from_[kBatch]{};
  std::size_t next_ = 0, count_ = 0;
  LinkCounters counters_;
};

speed_t baud_constant(int baud, const std::string& url) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: throw ConfigError("endpoint '" + url + "': unsupported baud rate " + std::to_string(baud));
  }
}

class SerialSource final : public ByteSource {
 public:
  // The baud rate is checked before the port is opened.
  explicit SerialSource(const Endpoint& e)
      : e_(e), speed_(baud_constant(e.baud, e.url)), fd_(::open(e.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC)) {
    if (!fd_) throw Error(os_error("endpoint '" + e.url + "': cannot open " + e.path));
    termios t{};
    if (::tcgetattr(fd_.get(), &t) != 0) throw Error(os_error("endpoint '" + e.url + "': not a serial port"));
    ::cfmakeraw(&t);  // bytes as they come: no line discipline, no echo, 8N1
    t.c_cflag |= CLOCAL | CREAD;
    ::cfsetispeed(&t, speed_);
    ::cfsetospeed(&t, speed_);
    if (::tcsetattr(fd_.get(), TCSANOW, &t) != 0) throw Error(os_error("endpoint '" + e.url + "': cannot configure"));
  }
  std::size_t read(std::span<std::uint8_t> b, std::chrono::milliseconds timeout) override {
    if (!readable(fd_.get(), timeout)) return 0;
    const ssize_t n = ::read(fd_.get(), b.data(), b.size());
    return n > 0 ? std::size_t(n) : 0;
  }
  bool connected() const noexcept override { return true; }
  const std::string& name() const noexcept override { return e_.url; }

 private:
  Endpoint e_;
  speed_t speed_;
  Fd fd_;
};

class FileSource final : public ByteSource {
 public:
  explicit FileSource(const Endpoint& e) : e_(e), f_(e.path, std::ios::binary) {
    if (!f_) throw Error("endpoint '" + e.url + "': cannot open " + e.path);
  }
  std::size_t read(std::span<std::uint8_t> b, std::chrono::milliseconds) override {
    f_.read(reinterpret_cast<char*>(b.data()), std::streamsize(b.size()));
    const auto n = std::size_t(f_.gcount());
    if (n == 0) finished_ = true;
    return n;
  }
  bool finished() const noexcept override { return finished_; }
  bool connected() const noexcept override { return !finished_; }
  const std::string& name() const noexcept override { return e_.url; }

 private:
  Endpoint e_;
  std::ifstream f_;
  bool finished_ = false;
};

// ---------------------------------------------------------------- sinks

class UdpSink final : public ByteSink {
 public:
  explicit UdpSink(const Endpoint& e) : e_(e), addr_(resolve(e)), s_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    if (!s_) throw Error(os_error("endpoint '" + e.url + "': socket"));
  }
  void write(std::span<const std::uint8_t> b) override {
    if (::sendto(s_.get(), b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&addr_), sizeof addr_) != ssize_t(b.size())) {
      dropped_ += long(b.size());
      ++dropped_messages_;
    }
  }
  long dropped_bytes() const noexcept override { return dropped_; }
  long dropped_messages() const noexcept override { return dropped_messages_; }
  const std::string& name() const noexcept override { return e_.url; }

 private:
  Endpoint e_;
  sockaddr_in addr_;
  Fd s_;
  long dropped_ = 0, dropped_messages_ = 0;
};

class FileSink final : public ByteSink {
 public:
  explicit FileSink(const Endpoint& e) : e_(e), f_(e.path, std::ios::binary | std::ios::trunc) {
    if (!f_) throw Error("endpoint '" + e.url + "': cannot create " + e.path);
  }
  void write(std::span<const std::uint8_t> b) override {
    f_.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
    f_.flush();
  }
  const std::string& name() const noexcept override { return e_.url; }

 private:
  Endpoint e_;
  std::ofstream f_;
};

}  // namespace

std::unique_ptr<ByteSource> open_source(const Endpoint& e) {
  switch (e.kind) {
    case Endpoint::Kind::tcp:
    case Endpoint::Kind::tcp_listen: return detail::make_tcp_source(e);
    case Endpoint::Kind::udp: return std::make_unique<UdpSource>(e);
    case Endpoint::Kind::serial: return std::make_unique<SerialSource>(e);
    case Endpoint::Kind::file: return std::make_unique<FileSource>(e);
  }
  throw ConfigError("endpoint '" + e.url + "': unknown kind");
}

std::unique_ptr<ByteSink> open_sink(const Endpoint& e, const SinkOptions& options) {
  switch (e.kind) {
    case Endpoint::Kind::tcp:
    case Endpoint::Kind::tcp_listen: return detail::make_tcp_sink(e, options, e.queue.value_or(options.queue_bytes));
    case Endpoint::Kind::udp: return std::make_unique<UdpSink>(e);
    case Endpoint::Kind::file:
      // With a queue, the writer never waits for the disk (nor for a FIFO's reader).
      if (options.queue_bytes > 0) return detail::make_queued_file_sink(e, options.queue_bytes);
      return std::make_unique<FileSink>(e);
    case Endpoint::Kind::serial: break;
  }
  throw ConfigError("endpoint '" + e.url + "': cannot write to a serial port here (use it as a source)");
}

}  // namespace midhmi::transport
