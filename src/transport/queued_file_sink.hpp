#pragma once
// A file sink that never makes its writer wait for the disk (or for the
// reader of a FIFO): write() copies each message into a ring of a fixed
// size and a thread of the sink's own writes the ring to the file. A
// message that does not fit is dropped whole and counted; nothing grows.
#include <cstddef>
#include <memory>

#include "midhmi/transport/byte_stream.hpp"

namespace midhmi::transport::detail {

/// `queue_bytes` > 0: the ring's size.
std::unique_ptr<ByteSink> make_queued_file_sink(const Endpoint& e, std::size_t queue_bytes);

}  // namespace midhmi::transport::detail
