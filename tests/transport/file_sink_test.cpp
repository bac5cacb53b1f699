// A file sink with a queue never makes its writer wait: not for a slow
// disk, not for a FIFO whose reader stalls. What does not fit its ring is
// dropped whole and counted; what it took reaches the file whole and in
// order.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string>

#include "midhmi/transport/byte_stream.hpp"
#include "midhmi_test.hpp"

namespace midhmi::transport {
namespace {

// Lines of one length: "{"window":"00042","pad":"xx...x"}\n".
std::string line(int k) {
  std::string n = std::to_string(k);
  return "{\"window\":\"" + std::string(5 - n.size(), '0') + n + "\",\"pad\":\"" + std::string(100, 'x') + "\"}\n";
}
std::span<const std::uint8_t> bytes(const std::string& s) { return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}; }

TEST(QueuedFileSink, WritesEveryMessageInOrderToAFile) {
  test::TempDir dir("queued-file");
  const auto path = dir / "c.jsonl";
  std::string all;
  {
    SinkOptions o;
    o.queue_bytes = 1 << 16;
    auto sink = open_sink(Endpoint::parse("file://" + path.string()), o);
    for (int k = 0; k < 300; ++k) {
      sink->write(bytes(line(k)));
      all += line(k);
      if (k % 50 == 0) {
        EXPECT_TRUE(sink->flush(std::chrono::seconds(10)));  // lets the ring wrap
      }
    }
    EXPECT_TRUE(sink->flush(std::chrono::seconds(10)));
    EXPECT_EQ(sink->dropped_messages(), 0);
  }
  EXPECT_EQ(test::read_file(path), all);
}

TEST(QueuedFileSink, AFifoWhoseReaderStallsDropsWholeMessagesAndHoldsUpNothing) {
  test::TempDir dir("queued-fifo");
  const auto path = dir / "commands.fifo";
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  const int reader = ::open(path.c_str(), O_RDONLY | O_NONBLOCK);  // there, but it reads nothing yet
  ASSERT_GE(reader, 0);
  ::fcntl(reader, F_SETPIPE_SZ, 4096);  // a pipe of one page: it is full at once
  SinkOptions o;
  o.queue_bytes = 8192;
  auto sink = open_sink(Endpoint::parse("file://" + path.string()), o);
  // Far more than the pipe (64 KiB) and the ring hold: every write returns.
  const int n = 5000;
  for (int k = 0; k < n; ++k) sink->write(bytes(line(k)));
  const long dropped = sink->dropped_messages();
  EXPECT_GT(dropped, n / 2);
  EXPECT_EQ(sink->dropped_bytes(), dropped * long(line(0).size()));  // whole messages only
  EXPECT_FALSE(sink->flush(std::chrono::milliseconds(200)));         // the reader still reads nothing
  sink.reset();                                                      // and the sink's end does not wait for it
  // What got through is whole lines, in order: 0, 1, 2, ... with gaps only where messages were dropped.
  std::string got;
  char buf[65536];
  for (ssize_t r; (r = ::read(reader, buf, sizeof buf)) > 0;) got.append(buf, std::size_t(r));
  ::close(reader);
  ASSERT_FALSE(got.empty());
  int last = -1;
  for (std::size_t at = 0; at < got.size();) {
    const std::size_t end = got.find('\n', at);
    ASSERT_NE(end, std::string::npos) << "a cut line at the end";
    const std::string l = got.substr(at, end + 1 - at);
    const int k = std::stoi(l.substr(11, 5));
    EXPECT_EQ(l, line(k));
    EXPECT_GT(k, last);
    last = k;
    at = end + 1;
  }
}

}  // namespace
}  // namespace midhmi::transport
