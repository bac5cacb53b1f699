#pragma once
// The TCP sources and sinks (tcp:// and tcp-listen://), for open_source and open_sink.
#include <cstddef>
#include <memory>

#include "midhmi/transport/byte_stream.hpp"

namespace midhmi::transport::detail {

std::unique_ptr<ByteSource> make_tcp_source(const Endpoint& e);
/// `queue`: SinkOptions::queue_bytes (0: wait for the client).
std::unique_ptr<ByteSink> make_tcp_sink(const Endpoint& e, std::size_t queue);

}  // namespace midhmi::transport::detail
