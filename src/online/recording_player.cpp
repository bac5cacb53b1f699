#include "midhmi/online/recording_player.hpp"

#include "midhmi/online/session.hpp"

namespace midhmi::online {

long play_recording(Decoder& d, const io::Recording& r, const std::function<void(const DecoderOutput&)>& on_output,
                    const std::string& source) {
  Session session(d);
  session.add_recording(r, source);
  CallbackSink sink([&](const DecoderOutput& out, const CommandContext&) { on_output(out); });
  session.add_sink(sink);
  return session.play();
}

}  // namespace midhmi::online
