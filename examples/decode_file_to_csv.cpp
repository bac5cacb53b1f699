// Offline decoding of a recording into a CSV, through the same Decoder as
// online (what `midhmi decode` does, in a page): time, debounced gesture,
// grip force and the robot command, one row per window step.
//
//   example_decode_file_to_csv RECORDING.h5 [MODEL.safetensors] > decoded.csv
//
// Without a model, the shipped default model for the recording's channels.
#include <cstdio>
#include <exception>

#include "midhmi/decoder.hpp"
#include "midhmi/online/recording_player.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/models/default_model.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s RECORDING.h5 [MODEL.safetensors]\n", argv[0]);
    return 2;
  }
  try {
    const midhmi::io::Recording r = midhmi::io::read_recording(argv[1]);
    const auto model = argc == 3 ? std::filesystem::path(argv[2]) : midhmi::models::default_model_for(r.emg ? r.emg->channels() : 0);
    midhmi::Decoder d = midhmi::Decoder::from_file(model);
    std::printf("t,valid,gesture,grip_force,robot_px,robot_py,robot_pz,robot_qw,robot_qx,robot_qy,robot_qz\n");
    midhmi::online::play_recording(
        d, r,
        [&](const midhmi::DecoderOutput& o) {
          // Each output says itself whether a robot may follow it.
          const auto& p = o.robot_position;
          const auto& q = o.robot_orientation;
          std::printf("%.6f,%d,%s,%.4f,%.5f,%.5f,%.5f,%.6f,%.6f,%.6f,%.6f\n", o.t, int(o.valid),
                      d.class_names()[std::size_t(o.gesture)].c_str(), o.grip_force, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(),
                      q.z());
        },
        argv[1]);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
}
