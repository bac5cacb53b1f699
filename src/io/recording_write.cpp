// write_recording(): a whole Recording through the same writer that streams,
// so that both kinds of file have one layout and one code path.
#include <system_error>

#include "hdf5_handle.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/io/recording_file.hpp"

namespace midhmi::io {

void write_recording(const std::filesystem::path& path, const Recording& r) {
  validate_recording(r, path);
  std::filesystem::path partial = path;
  partial += ".partial";
  try {
    RecordingWriter w(partial, RecordingInfo{r.subject, r.session, r.device, r.notes}, RecordingWriter::Mode::whole);
    if (r.emg) w.declare_emg(r.emg->channels(), r.emg->rate_hz, r.emg->layout, r.emg->pitch_mm);
    for (const auto* name : {"hand_imu", "forearm_imu"}) {
      const auto& imu = std::string_view(name) == "hand_imu" ? r.hand_imu : r.forearm_imu;
      if (imu) w.declare_imu(name, imu->rate_hz, imu->gravity, imu->has_acc(), imu->has_gyro(), imu->has_quat());
    }
    if (r.force) w.declare_force(r.force->rate_hz);
    if (r.mocap) w.declare_mocap(r.mocap->rate_hz);
    if (r.truth) w.write_truth(*r.truth);
    if (r.labels) w.write_labels(*r.labels);

    if (r.emg) w.append_emg(r.emg->t, r.emg->data);
    for (const auto* name : {"hand_imu", "forearm_imu"}) {
      const auto& imu = std::string_view(name) == "hand_imu" ? r.hand_imu : r.forearm_imu;
      if (imu) w.append_imu(name, imu->t, imu->acc, imu->gyro, imu->quat);
    }
    if (r.force) w.append_force(r.force->t, r.force->value);
    if (r.mocap) w.append_mocap(r.mocap->t, r.mocap->position, r.mocap->quat);
    w.close();
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(partial, ec);
    throw Error(path.string() + ": cannot rename " + partial.string() + " to it: " + why);
  }
}

}  // namespace midhmi::io
