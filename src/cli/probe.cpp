// midhmi probe: decodes a raw byte capture with the drivers' parsers and
// prints one CSV row per sample in SI units, then the parser's counters
// (docs/protocols.md, "midhmi probe").
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/drivers/armband_parser.hpp"
#include "midhmi/drivers/lpbus.hpp"
#include "midhmi/drivers/myo.hpp"

namespace midhmi::cli {
namespace {

using drivers::FrameCounters;

// Rows of named numeric cells. Columns are ordered by a rank each protocol
// gives them, so that a capture whose rows carry different fields (two
// LP-BUS configurations, several armband streams) still gets one header;
// a row leaves the cells of fields it lacks empty.
class Table {
 public:
  void column(int rank, std::string name) { names_.emplace(rank, std::move(name)); }
  void row() { rows_.emplace_back(); }
  void cell(int rank, const std::string& name, double value) {
    column(rank, name);
    rows_.back().emplace_back(rank, value);
  }
  void print(std::ostream& out) const {
    std::map<int, std::size_t> position;
    for (const auto& [rank, name] : names_) {
      out << (position.empty() ? "" : ",") << name;
      position.emplace(rank, position.size());
    }
    out << "\n";
    std::vector<std::string> cells(position.size());
    for (const auto& r : rows_) {
      std::fill(cells.begin(), cells.end(), std::string());
      for (const auto& [rank, value] : r) cells[position.at(rank)] = format_number(value);
      for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
      out << "\n";
    }
  }

 private:
  std::map<int, std::string> names_;
  std::vector<std::vector<std::pair<int, double>>> rows_;
};

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such capture file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open the capture");
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void print(const Table& t, const FrameCounters& c) {
  t.print(std::cout);
  std::cout << "frames_ok=" << c.frames_ok << " frames_bad=" << c.frames_bad << " bytes_skipped=" << c.bytes_skipped << "\n";
}

int probe_lpbus(const std::vector<std::uint8_t>& bytes, const std::optional<std::string>& config_hex) {
  namespace lp = drivers::lpbus;
  lp::ParserOptions options;
  if (config_hex) {
    try {
      options.config = lp::Config::parse(*config_hex);
    } catch (const ConfigError& e) {
      throw UsageError(std::string("--lpbus-config: ") + e.what());
    }
  }
  Table t;
  t.column(0, "timestamp_s");
  const auto columns = [&](const lp::Config& c) {
    for (const auto& f : lp::kFields) {
      for (unsigned k = 0; c.has(f.field) && k < f.components; ++k)
        t.column(1 + static_cast<int>(lp::value_offset(f.field) + k), std::string(f.columns[k]));
    }
  };
  if (options.config) columns(*options.config);
  lp::Parser parser(options);
  const auto on_sample = [&](const lp::Sample& s) {
    t.row();
    t.cell(0, "timestamp_s", s.timestamp_s);
    for (const auto& f : lp::kFields) {
      for (unsigned k = 0; s.has(f.field) && k < f.components; ++k)
        t.cell(1 + static_cast<int>(lp::value_offset(f.field) + k), std::string(f.columns[k]), s.get(f.field)[k]);
    }
  };
  parser.feed(bytes, on_sample);
  parser.finish(on_sample);
  const lp::ParserCounters c = parser.counters();
  std::cerr << "midhmi probe: lpbus: " << c.data_frames << " data frames, " << c.data_undecoded << " undecoded"
            << (parser.config() ? " (configuration " + parser.config()->describe() + ")" : " (no configuration: give --lpbus-config)")
            << ", " << c.frames_lost << " lost, " << c.timestamp_anomalies << " timestamp anomalies\n";
  print(t, c);
  return 0;
}

// Concatenated raw notifications: `size` bytes each, no framing; a
// trailing partial payload is one bad frame.
template <class Decode>
int probe_payloads(const std::vector<std::uint8_t>& bytes, std::size_t size, Decode&& decode) {
  Table t;
  FrameCounters c;
  for (std::size_t at = 0; at + size <= bytes.size(); at += size) {
    decode(std::span(bytes).subspan(at, size), c.frames_ok, t);
    ++c.frames_ok;
  }
  c.bytes_skipped = bytes.size() % size;
  c.frames_bad = c.bytes_skipped ? 1 : 0;
  print(t, c);
  return 0;
}

int probe_myo_emg(const std::vector<std::uint8_t>& bytes, double rate) {
  return probe_payloads(bytes, drivers::myo::kEmgPayloadSize, [&](std::span<const std::uint8_t> p, std::uint64_t k, Table& t) {
    const auto e = drivers::myo::decode_emg(p);
    for (std::size_t s = 0; s < 2; ++s) {
      t.row();
      t.cell(0, "timestamp_s", static_cast<double>(2 * k + s) / rate);
      for (std::size_t ch = 0; ch < drivers::myo::kEmgChannels; ++ch)
        t.cell(1 + static_cast<int>(ch), "emg_" + std::to_string(ch), e.samples[s][ch]);
    }
  });
}

int probe_myo_imu(const std::vector<std::uint8_t>& bytes, double rate) {
  return probe_payloads(bytes, drivers::myo::kImuPayloadSize, [&](std::span<const std::uint8_t> p, std::uint64_t k, Table& t) {
    const auto s = drivers::myo::decode_imu(p);
    static const char* const names[] = {"gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y", "acc_z", "qw", "qx", "qy", "qz"};
    t.row();
    t.cell(0, "timestamp_s", static_cast<double>(k) / rate);
    for (int i = 0; i < 3; ++i) t.cell(1 + i, names[i], s.gyro[i]);
    for (int i = 0; i < 3; ++i) t.cell(4 + i, names[3 + i], s.acc[i]);
    for (int i = 0; i < 4; ++i) t.cell(7 + i, names[6 + i], s.quaternion[i]);
  });
}

// Column names of an armband stream's channels by the kind's convention
// (armband_stream.hpp), or <kind>_<channel> when the channel count differs.
std::string armband_column(drivers::armband::StreamKind kind, std::size_t channels, std::size_t c) {
  using drivers::armband::StreamKind;
  static const char* const imu[] = {"acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z", "qw", "qx", "qy", "qz"};
  static const char* const mocap[] = {"pos_x", "pos_y", "pos_z", "mocap_qw", "mocap_qx", "mocap_qy", "mocap_qz"};
  switch (kind) {
    case StreamKind::emg: return "emg_" + std::to_string(c);
    case StreamKind::hand_imu:
      if (channels == 10) return imu[c];
      break;
    case StreamKind::forearm_imu:
      if (channels == 10) return std::string("forearm_") + imu[c];
      break;
    case StreamKind::force:
      if (channels == 1) return "force";
      break;
    case StreamKind::mocap:
      if (channels == 7) return mocap[c];
      break;
    case StreamKind::other: break;
  }
  return std::string(drivers::armband::to_string(kind)) + "_" + std::to_string(c);
}

int probe_armband(const std::vector<std::uint8_t>& bytes, long window) {
  namespace ab = drivers::armband;
  ab::ParserOptions options;
  options.reorder_window = static_cast<std::size_t>(window);
  ab::Parser decoder(options);
  Table t;
  t.column(0, "timestamp_s");
  t.column(1, "stream");
  t.column(2, "sequence");
  const auto on_frame = [&](const ab::FrameView& f) {
    const auto& h = f.header;
    // Ranks keep each kind's channels together, kinds in enum order.
    const int base = 100 + 100000 * (h.kind == ab::StreamKind::other ? 6 : static_cast<int>(h.kind));
    for (std::size_t s = 0; s < h.samples; ++s) {
      t.row();
      t.cell(0, "timestamp_s", f.time_s(s));
      t.cell(1, "stream", h.stream_id);
      t.cell(2, "sequence", h.sequence);
      for (std::size_t c = 0; c < h.channels; ++c)
        t.cell(base + static_cast<int>(c), armband_column(h.kind, h.channels, c), f.value(s, c));
    }
  };
  decoder.feed(bytes, on_frame);
  decoder.finish(on_frame);
  const ab::ParserCounters c = decoder.counters();
  std::cerr << "midhmi probe: armband: " << c.delivered << " frames delivered, " << c.lost << " lost, " << c.duplicates
            << " duplicates, " << c.reordered << " reordered, " << c.late << " late, " << c.restarts << " restarts, "
            << c.streams_dropped << " of untracked streams\n";
  print(t, c);
  return 0;
}

}  // namespace

int run_probe(int argc, char** argv) {
  Args args("probe",
            "Decodes a raw byte capture with midhmi's protocol parsers and prints one CSV row per decoded sample in SI "
            "units, then a last line frames_ok=N frames_bad=M bytes_skipped=K (docs/protocols.md). A summary of data "
            "frames, losses and reordering goes to stderr.");
  args.required("protocol", "lpbus|myo-emg|myo-imu|armband", "the capture's protocol")
      .required("input", "BYTES.bin", "the capture: the bytes as they come off the wire (lpbus, armband) or raw "
                                      "notification payloads back to back, 16 (myo-emg) or 20 (myo-imu) bytes each")
      .option("lpbus-config", "HEX",
              "lpbus: the sensor's configuration register as GET_CONFIG reports it, e.g. 0x00441004 (default: the "
              "register of a GET_CONFIG reply in the capture)")
      .option("rate", "HZ", "myo-emg, myo-imu: the sample rate for timestamp_s (default 200 for EMG, 50 for IMU)")
      .option("reorder-window", "N", "armband: frames per stream held back to undo reordering (1 for TCP)", "8")
      .epilog(
          "Columns (as the protocol provides):\n"
          "  lpbus    timestamp_s, then per enabled field: gyro_x.. (rad/s), acc_x.. (m/s^2), mag_x.. (uT),\n"
          "           angvel_x.. (rad/s), qw, qx, qy, qz, euler_x.. (rad), lin_acc_x.. (m/s^2), pressure (Pa),\n"
          "           altitude (m), temperature (degC), heave (m)\n"
          "  myo-emg  timestamp_s, emg_0..emg_7 (raw int8 counts; two rows per notification)\n"
          "  myo-imu  timestamp_s, gyro_x.. (rad/s), acc_x.. (m/s^2), qw, qx, qy, qz\n"
          "  armband  timestamp_s (device time), stream, sequence, then the channels: emg_<i>; acc_x.. gyro_x.. qw..\n"
          "           (hand_imu), forearm_acc_x.. (forearm_imu), force, pos_x.. mocap_qw.. (mocap), or <kind>_<i>\n"
          "Example:\n"
          "  midhmi probe --protocol lpbus --input capture.bin --lpbus-config 0x00441004");
  if (!args.parse(argc, argv, std::cout)) return 0;
  const std::string protocol = args.get_choice("protocol", {"lpbus", "myo-emg", "myo-imu", "armband"});
  const auto config = args.get_optional("lpbus-config");
  if (config && protocol != "lpbus") throw UsageError("--lpbus-config applies to --protocol lpbus only");
  double rate = protocol == "myo-emg" ? drivers::myo::kEmgRateHz : drivers::myo::kImuRateHz;
  if (args.has("rate")) {
    if (protocol != "myo-emg" && protocol != "myo-imu")
      throw UsageError("--rate applies to myo-emg and myo-imu only (the others carry timestamps)");
    rate = args.get_double("rate");
    if (!(rate > 0) || !std::isfinite(rate)) throw UsageError("--rate: must be a positive number");
  }
  const long window = args.get_int("reorder-window");
  if (window < 1 || window > 1024) throw UsageError("--reorder-window: must be 1 to 1024");
  const auto bytes = read_bytes(args.get("input"));
  if (protocol == "lpbus") return probe_lpbus(bytes, config);
  if (protocol == "myo-emg") return probe_myo_emg(bytes, rate);
  if (protocol == "myo-imu") return probe_myo_imu(bytes, rate);
  return probe_armband(bytes, window);
}

}  // namespace midhmi::cli
