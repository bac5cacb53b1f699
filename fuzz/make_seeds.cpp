// Writes the seed corpora of the fuzz targets, one folder per target under
// the folder given, from midhmi's own encoders and writers: valid inputs
// the mutations start from. Run by scripts/fuzz.sh.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "midhmi/drivers/armband_stream.hpp"
#include "midhmi/drivers/auth_frame.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/lpbus.hpp"
#include "midhmi/drivers/myo.hpp"
#include "midhmi/drivers/myo_bridge.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/io/safetensors.hpp"
#include "midhmi/online/command_json.hpp"

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;
using namespace midhmi;
constexpr std::uint64_t kTestSession = 0x1122334455667788;  // one session for every frame a test signs
using namespace midhmi::drivers;

namespace {

fs::path root;

void seed(const std::string& target, const std::string& name, const Bytes& bytes) {
  fs::create_directories(root / target);
  std::ofstream f(root / target / name, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void add(Bytes& to, const Bytes& from) { to.insert(to.end(), from.begin(), from.end()); }

Bytes u32(std::uint32_t v) {
  Bytes b(4);
  store_u32(b.data(), v);
  return b;
}

void lpbus_seeds() {
  using lpbus::Field;
  const std::vector<lpbus::Config> configs{
      lpbus::Config::make({Field::gyro, Field::acc, Field::quaternion}, 100, false),
      lpbus::Config::make({Field::gyro, Field::acc, Field::mag, Field::angular_velocity, Field::quaternion, Field::euler,
                           Field::linear_acc, Field::pressure, Field::altitude, Field::temperature, Field::heave},
                          400, true),
      lpbus::Config::make({Field::linear_acc, Field::euler}, 25, false)};
  int n = 0;
  for (const auto& c : configs) {
    Bytes s = u32(c.register_value());
    s.push_back(6);
    s.push_back(static_cast<std::uint8_t>(n));  // bit 0: follow configuration replies
    for (std::uint32_t t = 0; t < 3; ++t) {
      lpbus::Sample x;
      x.timestamp_ticks = 1000 + 4 * t * (t == 2 ? 2 : 1);
      for (std::size_t i = 0; i < x.values.size(); ++i) x.values[i] = 0.1 * static_cast<double>(i) - 0.5;
      add(s, lpbus::encode_frame(1, 9, lpbus::encode_data(x, c)));
      if (t == 1) s.push_back(lpbus::kStart);
    }
    seed("lpbus", "data_" + std::to_string(n++), s);
  }
  Bytes reply = u32(0);
  reply.push_back(0);
  reply.push_back(1);
  add(reply, lpbus::encode_frame(1, 4, u32(configs[0].register_value())));
  lpbus::Sample x;
  add(reply, lpbus::encode_frame(1, 9, lpbus::encode_data(x, configs[0])));
  add(reply, lpbus::encode_frame(1, 0, {}));
  seed("lpbus", "config_reply", reply);
  Bytes setup = u32(configs[1].register_value());
  setup.push_back(2);
  setup.push_back(9);
  add(setup, lpbus::streaming_setup(configs[1]));
  seed("lpbus", "commands", setup);
}

void myo_seeds() {
  myo::EmgPayload e;
  for (std::size_t i = 0; i < 16; ++i) e.samples[i / 8][i % 8] = static_cast<std::int8_t>(i * 15 - 100);
  const auto emg = myo::encode_emg(e);
  myo::ImuSample s;
  s.quaternion = {0.7, 0.1, -0.7, 0.1};
  s.acc = {0.1, 9.7, -0.3};
  s.gyro = {0.5, -1.5, 3.0};
  const auto imu = myo::encode_imu(myo::from_si(s));
  const auto mode = myo::encode_set_mode({myo::EmgMode::send_emg_raw, myo::ImuMode::send_data, myo::ClassifierMode::disabled});
  seed("myo", "emg", Bytes(emg.begin(), emg.end()));
  seed("myo", "imu", Bytes(imu.begin(), imu.end()));
  seed("myo", "set_mode", Bytes(mode.begin(), mode.end()));
  Bytes both(emg.begin(), emg.end());
  both.insert(both.end(), imu.begin(), imu.end());
  seed("myo", "emg_imu", both);

  Bytes bridge{3, 40};
  for (std::uint32_t k = 0; k < 3; ++k) {
    add(bridge, myo::encode_bridge_frame(myo::BridgeKind::emg, k, 1000 * k, Bytes(emg.begin(), emg.end())));
    add(bridge, myo::encode_bridge_frame(myo::BridgeKind::imu, 2 * k, 1000 * k + 500, Bytes(imu.begin(), imu.end())));
    if (k == 1) add(bridge, {0x4D, 0x59, 0x4F, 0x42, 7});
  }
  seed("myo_bridge", "frames", bridge);
}

void armband_seeds() {
  using armband::SampleFormat;
  using armband::StreamKind;
  const auto frame = [](StreamKind kind, std::uint16_t id, std::uint32_t seq, SampleFormat fmt, std::uint16_t samples,
                        std::uint16_t channels) {
    armband::Header h;
    h.kind = kind;
    h.stream_id = id;
    h.sequence = seq;
    h.device_time_ns = 5'000'000'000ull + seq * 1'000'000ull;
    h.sample_period_ns = 500'000;
    h.samples = samples;
    h.channels = channels;
    h.format = fmt;
    h.scale = fmt == SampleFormat::float32 ? 1.0f : 0.5f;
    std::vector<double> v(std::size_t{samples} * channels);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.5 * static_cast<double>(i % 200) - 20.0;
    return armband::encode_frame(h, armband::pack_values(fmt, h.scale, v));
  };
  Bytes s{0x13, 5, 60};
  for (const std::uint32_t seq : {0u, 1u, 3u, 2u, 2u, 5u}) add(s, frame(StreamKind::emg, 1, seq, SampleFormat::int16, 4, 8));
  add(s, frame(StreamKind::hand_imu, 2, 0, SampleFormat::float32, 2, 10));
  add(s, frame(StreamKind::force, 3, 0, SampleFormat::int24, 3, 1));
  add(s, {0x4D, 0x48, 0x41, 0x53, 1, 1});
  add(s, frame(StreamKind::hand_imu, 2, 1, SampleFormat::float32, 2, 10));
  seed("armband", "streams", s);
  Bytes m{0x00, 0, 0};
  add(m, frame(StreamKind::mocap, 9, 0xFFFFFFFF, SampleFormat::float32, 1, 7));
  add(m, frame(StreamKind::mocap, 9, 0, SampleFormat::float32, 1, 7));
  add(m, frame(StreamKind::other, 4, 7, SampleFormat::int24, 2, 3));
  seed("armband", "wrap", m);
}

// Frames signed with the key of fuzz_auth (and of the test vectors: bytes 0..31).
void auth_seeds() {
  Bytes key(32);
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(i);
  const LinkKey k(key);
  armband::Header h;
  h.samples = 2;
  h.channels = 2;
  h.format = armband::SampleFormat::int16;
  const Bytes emg = armband::encode_frame(h, Bytes(8, 3));
  // Option byte: content - 1 in bits 0-1, window - 1 in bits 2-7; then 2 chunk-size bytes.
  auth::Signer arm(k, auth::links::emg, auth::Content::armband, kTestSession, auth::Counting::sequence, 1000);
  // Session byte: bit 0 challenged (in kTestSession), bit 1 a freshness bound; then the options byte.
  Bytes s{0x00, 0x00, 7, 90};
  for (int i = 0; i < 3; ++i) add(s, arm.sign(emg));
  const Bytes replayed = arm.sign(emg);
  add(s, replayed);
  add(s, replayed);
  add(s, emg);  // a plain frame
  add(s, {0x4D, 0x48, 0x41, 0x55, 1, 1, 40, 0});  // a false start
  add(s, arm.sign(emg));
  seed("auth", "armband_stream", s);
  Bytes d{0x02, 0x1C, 91, 91};  // fresh; window 8; chunks of 92 bytes: one frame per datagram
  auth::Signer arm2(k, auth::links::emg, auth::Content::armband, kTestSession, auth::Counting::sequence, 5);
  std::vector<Bytes> f;
  for (int i = 0; i < 4; ++i) f.push_back(arm2.sign(emg));
  for (int i : {0, 2, 1, 3, 1}) add(d, f[static_cast<std::size_t>(i)]);
  seed("auth", "armband_datagrams", d);
  auth::Signer hand(k, auth::links::hand_imu, auth::Content::lpbus, kTestSession, auth::Counting::sequence, 0), fore(k, auth::links::forearm_imu, auth::Content::lpbus, kTestSession, auth::Counting::sequence, 0);
  Bytes l{0x01, 0x02, 3, 50};  // challenged
  add(l, hand.sign(lpbus::goto_command_mode()));
  add(l, fore.sign(lpbus::goto_stream_mode()));  // another link
  add(l, lpbus::goto_stream_mode());             // plain
  add(l, hand.sign(lpbus::set_stream_frequency(400)));
  seed("auth", "lpbus", l);
  auth::Signer cmd(k, auth::links::commands, auth::Content::json_lines, kTestSession, auth::Counting::sequence, 1);
  Bytes j{0x01, 0x03, 20, 60};
  const std::string line = "{\"t\":1.5,\"window\":3,\"valid\":true}\n";
  add(j, cmd.sign(Bytes(line.begin(), line.end())));
  add(j, Bytes(line.begin(), line.end()));
  add(j, cmd.sign(Bytes(line.begin(), line.end())));
  seed("auth", "json_lines", j);
  auth::Signer bridge(k, auth::links::myo_bridge, auth::Content::myo_bridge, kTestSession, auth::Counting::sequence, 9);
  Bytes b{0x00, 0x01, 63, 63};
  add(b, bridge.sign(myo::encode_bridge_frame(myo::BridgeKind::emg, 0, 0, Bytes(16, 1))));
  seed("auth", "myo_bridge", b);
  // A challenge where the stream starts: the challenge decoder's seed.
  Bytes c{0x01, 0x00, 19, 19};
  const auto challenge = auth::Challenge{auth::links::emg, auth::Content::armband, kTestSession}.encode();
  c.insert(c.end(), challenge.begin(), challenge.end());
  add(c, arm.sign(emg));
  seed("auth", "challenge", c);
  // An earlier session's frame after the present one's (announced), and a version 1 frame.
  auth::Signer earlier(k, auth::links::emg, auth::Content::armband, 0x99, auth::Counting::sequence, 10);
  Bytes e{0x00, 0x00, 60, 60};
  add(e, arm.sign(emg));
  add(e, earlier.sign(emg));
  add(e, {0x4D, 0x48, 0x41, 0x55, 1, 1, 12, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0});
  add(e, Bytes(12 + 16, 7));
  seed("auth", "sessions", e);
}

void safetensors_seeds() {
  io::SafetensorsWriter w;
  const std::vector<float> f{1.0f, -2.5f, 3.0f, 0.0f, 1e-3f, 7.0f};
  const std::vector<std::int64_t> i{1, -2, 3};
  const std::vector<std::uint8_t> u{0, 255};
  w.add<float>("weight", {2, 3}, f);
  w.add<std::int64_t>("index", {3}, i);
  w.add<std::uint8_t>("bytes", {2}, u);
  w.set_metadata("format", "pt");
  seed("safetensors", "three", w.bytes());
  io::SafetensorsWriter s;
  const bool flag[1] = {true};
  s.add<bool>("flag", {}, std::span<const bool>(flag, 1));
  s.add<float>("empty", {0, 3}, std::span<const float>());
  seed("safetensors", "scalar_and_empty", s.bytes());
  io::SafetensorsWriter h;
  h.add("half", io::Dtype::F16, {2}, Bytes{0x00, 0x3C, 0x00, 0xC0});
  h.add("bf", io::Dtype::BF16, {1}, Bytes{0x80, 0x3F});
  seed("safetensors", "half", h.bytes());
}

Bytes text(const std::string& s, std::uint8_t flags) {
  Bytes b{flags};
  b.insert(b.end(), s.begin(), s.end());
  return b;
}

// The shipped protocols' shape, and one with every field.
void protocol_seeds() {
  const auto plain = [](const std::string& s) { return std::vector<std::uint8_t>(s.begin(), s.end()); };
  seed("protocol", "grasps", plain(R"({"name":"paper-grasps","rest":"Re","gestures":["CG","SG","LG","HG","PP","TP","LP"],)"
                                   R"("repetitions":1,"hold_s":4,"rest_s":3,"lead_in_s":5})"));
  seed("protocol", "minimal", plain(R"({"name":"m","gestures":["Hand Close"]})"));
  seed("protocol", "every_field", plain(R"({"name":"x","description":"d","rest":"Neutral","gestures":["A","B"],"repetitions":3,)"
                                        R"("hold_s":0.5,"rest_s":0.25,"lead_in_s":0})"));
}

// Command lines as serve writes them: a window, and a hold without a pose.
void command_seeds() {
  const auto plain = [](const std::string& s) { return std::vector<std::uint8_t>(s.begin(), s.end()); };
  const std::vector<std::string> classes = {"Re", "CG"};
  DecoderOutput o;
  o.t = 1.5;
  o.window = 40;
  o.valid = true;
  o.gesture_valid = true;
  o.probabilities = Eigen::VectorXf::Constant(2, 0.5f);
  o.predicted = 1;
  o.gesture = 1;
  o.grip_force = 3.25;
  std::string line;
  online::format_command(line, o, classes, {.concealed = 2, .latency_s = 0.004});
  seed("command", "window", plain(line));
  o.valid = false;
  o.flags = kEmgSilent;
  o.window = -1;
  o.has_pose = false;
  online::format_command(line, o, classes, {});
  seed("command", "hold_without_pose", plain(line));
}

void csv_seeds() {
  seed("csv", "plain", text("emg_0,emg_1\n1,2\n3,4\n5,6.5\n", 0x01));
  seed("csv", "time_label_force",
       text("# comment\nt,emg_0,emg_1,label,force\n0,1,2,0,5\n0.001,3,4,1,6\n0.002,-1e3,4.5,1,7\n", 0x0F));
  seed("csv", "file_label", text("emg_0,emg_1,x\n1,2,3\n\n4,5,6\n", 0x71));
  seed("csv", "layout", text("emg_a,emg_b\n1,2\n", 0x81));
}

void recording_seeds(const fs::path& tmp) {
  io::Recording r;
  r.subject = "S1";
  r.session = "a";
  r.device = "seed";
  io::EmgStream e;
  e.rate_hz = 1000;
  e.data = io::Rows<float>::Zero(4, 2);
  for (int k = 0; k < 4; ++k) {
    e.t.push_back(k * 0.001);
    e.data(k, 0) = static_cast<float>(k);
    e.data(k, 1) = -static_cast<float>(k);
  }
  r.emg = e;
  io::ImuStream imu;
  imu.rate_hz = 100;
  imu.t = {0.0, 0.01, 0.02};
  imu.acc = io::Rows<double>::Zero(3, 3);
  imu.gyro = io::Rows<double>::Zero(3, 3);
  imu.quat = io::Rows<double>::Zero(3, 4);
  imu.quat.col(0).setOnes();
  imu.acc.col(2).setConstant(9.80665);
  r.hand_imu = imu;
  io::LabelStream l;
  l.t_start = {0.0};
  l.t_end = {0.003};
  l.gesture = {1};
  l.names = {"Re", "CG"};
  r.labels = l;
  const auto read = [](const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  };
  io::write_recording(tmp / "whole.h5", r);
  seed("recording", "whole", read(tmp / "whole.h5"));
  {
    io::RecordingWriter w(tmp / "streamed.h5", {"S2", "b", "seed", ""});
    w.declare_emg(2, 1000.0, "1x2");
    w.declare_force(10.0);
    const std::vector<double> t{0.0, 0.001};
    w.append_emg(t, e.data.topRows(2));
    const std::vector<double> ft{0.0}, fv{1.5};
    w.append_force(ft, fv);
    w.flush();
    w.close();
  }
  seed("recording", "streamed", read(tmp / "streamed.h5"));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds OUTDIR\n");
    return 2;
  }
  root = argv[1];
  lpbus_seeds();
  myo_seeds();
  armband_seeds();
  auth_seeds();
  safetensors_seeds();
  csv_seeds();
  protocol_seeds();
  command_seeds();
  const fs::path tmp = fs::temp_directory_path() / ("midhmi-fuzz-seeds-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  recording_seeds(tmp);
  fs::remove_all(tmp);
  return 0;
}
