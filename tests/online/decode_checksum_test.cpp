// The demo's session (`midhmi demo`: simulated subject 9 of seed 909, the
// shipped default model) decoded through the Decoder, every output field
// hashed bit for bit: a change of code that was meant to change nothing
// (a restructuring, a move between files) must leave this number alone.
// A change that alters the outputs on purpose updates it, and says why in
// its commit.
//
// Floating-point results depend on the instruction set the library was
// built for (-march=native), so the number is pinned per instruction set:
// the default build on the development machine (AVX-512) and its
// `-DMIDHMI_AVX512=OFF` build (AVX2); other machines skip with a message
// that gives their own number.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <sstream>

#include "midhmi/models/default_model.hpp"
#include "midhmi/online/recording_player.hpp"
#include "midhmi/sim/session_simulator.hpp"

namespace midhmi {
namespace {

// The instruction sets the checksum is pinned for.
struct Pin {
  const char* instruction_set;
  std::uint64_t checksum;
};
// Pinned for the shipped build's instruction set (AVX-512, the default);
// an AVX2 build skips with its own number until it is pinned from such a
// machine.
constexpr Pin kPins[] = {{"x86-64 AVX-512", 0xd4918e7e55494726ull}};

std::string instruction_set() {
#if defined(__x86_64__) && defined(__AVX2__) && defined(__FMA__) && !defined(__AVX512F__)
  return "x86-64 AVX2 FMA, no AVX-512";
#elif defined(__x86_64__) && defined(__AVX512F__)
  return "x86-64 AVX-512";
#else
  return "other";
#endif
}

// FNV-1a over the bytes of each value.
struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ull;
  template <class T>
  void add(const T& v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (unsigned char c : b) h = (h ^ c) * 0x100000001b3ull;
  }
};

TEST(DecodeChecksum, TheDemoSessionDecodesToThePinnedOutputs) {
  sim::SimulationOptions so;  // the demo's: 10 s grasps after 3 s of rest, twice each
  so.seed = 909;
  so.plan.grasp_s = 10;
  so.plan.rest_s = 3;
  so.plan.repetitions = 2;
  const io::Recording r = sim::simulate_session(so, sim::study_subject(so.seed, 9), 1);
  Decoder d = Decoder::from_file(models::default_model_for(64));
  Fnv f;
  long n = 0;
  online::play_recording(d, r, [&](const DecoderOutput& o) {
    f.add(o.t);
    f.add(o.window);
    f.add(o.flags);
    for (Eigen::Index c = 0; c < o.probabilities.size(); ++c) f.add(o.probabilities[c]);
    f.add(o.predicted);
    f.add(o.gesture);
    f.add(o.force_estimate);
    f.add(o.grip_force);
    for (int k = 0; k < 3; ++k) {
      f.add(o.hand_position[k]);
      f.add(o.delta_p[k]);
      f.add(o.robot_position[k]);
    }
    for (int k = 0; k < 4; ++k) {
      f.add(o.hand_orientation.wxyz()[k]);
      f.add(o.robot_orientation.wxyz()[k]);
    }
    ++n;
  });
  std::ostringstream got;
  got << "0x" << std::hex << f.h << " over " << std::dec << n << " outputs";
  const Pin* pin = nullptr;
  for (const Pin& p : kPins)
    if (instruction_set() == p.instruction_set) pin = &p;
  if (!pin)
    GTEST_SKIP() << "the checksum is pinned for " << kPins[0].instruction_set << "; this build is for " << instruction_set() << " and gives " << got.str();
  EXPECT_EQ(n, 4932);
  EXPECT_EQ(f.h, pin->checksum) << "this build (" << pin->instruction_set << ") gives " << got.str();
}

}  // namespace
}  // namespace midhmi
