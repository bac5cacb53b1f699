#pragma once
// The TCP sources and sinks (tcp:// and tcp-listen://), for open_source and open_sink.
#include <cstddef>
#include <memory>

#include "midhmi/transport/byte_stream.hpp"

namespace midhmi::transport::detail {

std::unique_ptr<ByteSource> make_tcp_source(const Endpoint& e);
/// `queue`: the bytes held per slow client, the URL's or options.queue_bytes (0: wait for the client).
std::unique_ptr<ByteSink> make_tcp_sink(const Endpoint& e, const SinkOptions& options, std::size_t queue);

}  // namespace midhmi::transport::detail
