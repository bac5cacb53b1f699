// The queued file sink: one ring of bytes under a mutex, the writer thread
// writing what is there from outside the lock (the producer only ever
// writes to the free part of the ring).
#include "queued_file_sink.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "midhmi/core/error.hpp"

namespace midhmi::transport::detail {
namespace {

using std::chrono::milliseconds;

// What the sink and its thread share; the thread keeps it alive should the
// sink have to leave it behind on a disk that does not come back.
struct Shared {
  int fd = -1;
  std::vector<std::uint8_t> ring;
  std::size_t head = 0, used = 0;  // the bytes waiting: ring[head ..] wrapping, `used` of them
  bool stop = false, failed = false;
  bool abandoned = false;  // a flush gave up on what waits: the thread drops it
  std::mutex mutex;
  std::condition_variable changed;
  ~Shared() {
    if (fd >= 0) ::close(fd);
  }
};

void write_ring(const std::shared_ptr<Shared>& s) {
  std::unique_lock lock(s->mutex);
  for (;;) {
    s->changed.wait(lock, [&] { return s->used > 0 || s->stop; });
    if (s->used == 0 && s->stop) return;
    if (s->failed || s->abandoned) {  // the file cannot be written: what comes is dropped (counted by the sink)
      s->used = 0;
      s->changed.notify_all();
      continue;
    }
    const std::size_t n = std::min(s->used, s->ring.size() - s->head);
    const std::uint8_t* p = s->ring.data() + s->head;
    lock.unlock();
    // A FIFO without a reader, or a full pipe: wait for room, but look at `stop` every 100 ms.
    pollfd w{s->fd, POLLOUT, 0};
    const int ready = ::poll(&w, 1, 100);
    const ssize_t k = ready > 0 ? ::write(s->fd, p, n) : 0;
    const bool broken = (ready > 0 && (w.revents & (POLLERR | POLLHUP)) && k <= 0) ||
                        (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
    lock.lock();
    if (k > 0) {
      s->head = (s->head + std::size_t(k)) % s->ring.size();
      s->used -= std::size_t(k);
      s->changed.notify_all();
    }
    if (broken) s->failed = true;
    if (s->stop && ready <= 0) return;  // stopped while the file takes nothing: the rest is left
  }
}

class QueuedFileSink final : public ByteSink {
 public:
  QueuedFileSink(const Endpoint& e, std::size_t queue_bytes) : e_(e), s_(std::make_shared<Shared>()) {
    // Non-blocking, so that a FIFO whose reader stalls holds up only the thread, which still hears `stop`.
    s_->fd = ::open(e.path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NONBLOCK, 0644);
    if (s_->fd < 0) throw Error("endpoint '" + e.url + "': cannot create " + e.path + ": " + std::strerror(errno));
    s_->ring.resize(queue_bytes);
    thread_ = std::thread([s = s_] { write_ring(s); });
  }
  ~QueuedFileSink() override {
    {
      std::lock_guard lock(s_->mutex);
      s_->stop = true;
    }
    s_->changed.notify_all();
    thread_.join();
  }

  void write(std::span<const std::uint8_t> b) override {
    {
      std::lock_guard lock(s_->mutex);
      if (s_->failed || s_->abandoned || s_->used + b.size() > s_->ring.size()) {
        dropped_ += long(b.size());
        ++dropped_messages_;
        return;
      }
      std::size_t tail = (s_->head + s_->used) % s_->ring.size();
      for (std::size_t done = 0; done < b.size();) {
        const std::size_t n = std::min(b.size() - done, s_->ring.size() - tail);
        std::copy_n(b.data() + done, n, s_->ring.data() + tail);
        done += n;
        tail = (tail + n) % s_->ring.size();
      }
      s_->used += b.size();
    }
    s_->changed.notify_all();
  }
  long dropped_bytes() const noexcept override { return dropped_; }
  long dropped_messages() const noexcept override { return dropped_messages_; }
  const std::string& name() const noexcept override { return e_.url; }
  bool flush(milliseconds timeout) override {
    std::unique_lock lock(s_->mutex);
    if (s_->changed.wait_for(lock, timeout, [&] { return s_->used == 0; })) return !s_->failed;
    dropped_ += long(s_->used);
    ++dropped_messages_;  // at least one message did not reach the file
    s_->abandoned = true;  // the thread drops it (it may be writing from the ring right now)
    s_->changed.notify_all();
    return false;
  }

 private:
  Endpoint e_;
  std::shared_ptr<Shared> s_;
  std::thread thread_;
  long dropped_ = 0, dropped_messages_ = 0;
};

}  // namespace

std::unique_ptr<ByteSink> make_queued_file_sink(const Endpoint& e, std::size_t queue_bytes) {
  return std::make_unique<QueuedFileSink>(e, queue_bytes);
}

}  // namespace midhmi::transport::detail
