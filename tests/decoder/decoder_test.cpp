// The Decoder on pushed samples: it computes exactly what the offline
// pipeline computes, holds safely when streams stop, rejects bad samples,
// limits the command's speed, and allocates nothing after warm-up.
#include "midhmi/decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "allocation_counter.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/decoder/debouncer.hpp"
#include "midhmi/decoder/grasp_evidence.hpp"
#include "midhmi/geometry/so3.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi/signal/aligned_session.hpp"
#include "midhmi/signal/windows.hpp"
#include "midhmi/sim/imu_model.hpp"
#include "midhmi/sim/kinematics.hpp"
#include "midhmi_test.hpp"
#include "small_session.hpp"
#include "thrown_message.hpp"

MIDHMI_DEFINE_ALLOCATION_COUNTER

namespace midhmi {
namespace {

using V = Eigen::Vector3d;
const std::filesystem::path kModel = test::fixtures_dir() / "model_small.safetensors";  // 8 channels, windows 15 / 8 at 2 kHz

std::vector<DecoderOutput> decode_all(Decoder& d, const io::Recording& r) {
  std::vector<DecoderOutput> out;
  DecoderOutput o;
  test::Pusher p{r};
  while (p.next(d))
    while (d.poll(o)) out.push_back(o);
  d.flush();
  while (d.poll(o, r.emg->t.back())) out.push_back(o);
  return out;
}

// align_session runs the Decoder's own alignment (signal::SessionAligner),
// so the windows are the same bit for bit, and so are the network outputs.
TEST(Decoder, ComputesExactlyWhatTheOfflinePipelineComputes) {
  const io::Recording r = test::small_recording(2.0, 1);
  Decoder d = Decoder::from_file(kModel);
  const auto outputs = decode_all(d, r);
  // The same windows through align_session, make_windows and a fresh ADF-Net.
  auto model = models::Model<float>::load(kModel);
  signal::AlignOptions ao;
  ao.wrist = model.metadata().wrist;
  ao.q_offset = model.metadata().q_offset;
  const auto s = signal::align_session(r, ao);
  signal::WindowOptions wo;
  wo.samples = {model.metadata().window.length, model.metadata().window.step};
  wo.exclude_invalid = wo.exclude_unlabelled = false;
  const auto windows = signal::make_windows(s, wo);
  ASSERT_EQ(outputs.size(), windows.size());
  int valid = 0;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    ASSERT_EQ(outputs[i].window, long(i));
    EXPECT_DOUBLE_EQ(outputs[i].t, windows[i].t_end);
    EXPECT_EQ(outputs[i].valid, windows[i].valid) << "window " << i;
    if (!windows[i].valid) continue;
    ++valid;
    const nn::Mat<float> emg = s.emg.block(Eigen::Index(windows[i].first), 0, 15, 8).transpose();
    const nn::Mat<float> wrist = s.wrist.block(Eigen::Index(windows[i].first), 0, 15, 4).transpose();
    nn::Vec<float> logits(8);
    model.adf()->forward(emg, wrist, logits);
    const nn::Vec<float> p = (logits.array() - logits.maxCoeff()).exp();
    const nn::Vec<float> expected = p / p.sum();
    EXPECT_TRUE((outputs[i].probabilities.array() == expected.array()).all()) << "window " << i;
    Eigen::Index arg;
    logits.maxCoeff(&arg);
    EXPECT_EQ(outputs[i].predicted, int(arg));
  }
  EXPECT_GT(valid, 480);  // all but the few at the very start and end
  EXPECT_EQ(d.stats().emg_samples, 4000);
  EXPECT_EQ(d.stats().rejected_emg, 0);
}

// The gesture is the policy's decision over the windows' outputs: the
// evidence over each window's log-probabilities (its logits less one
// constant), or the debounce of each window's arg-max; an invalid window
// leaves the decision as it was (and interrupts the evidence).
TEST(Decoder, TheGestureIsThePolicysDecisionOverTheWindows) {
  const io::Recording r = test::small_recording(2.0, 1);
  DecoderOptions evidence_options;
  evidence_options.evidence_restart_windows = 5;
  evidence_options.evidence_margin = 1.5;
  DecoderOptions debounce_options;
  debounce_options.gesture_policy = decoder::GesturePolicy::debounce;
  Decoder by_evidence = Decoder::from_file(kModel, evidence_options), by_debounce = Decoder::from_file(kModel, debounce_options);
  const auto evidence_out = decode_all(by_evidence, r), debounce_out = decode_all(by_debounce, r);
  ASSERT_EQ(evidence_out.size(), debounce_out.size());
  decoder::GraspEvidence evidence(8, {.change = evidence_options.debounce_windows,
                                      .restart = evidence_options.evidence_restart_windows,
                                      .margin = evidence_options.evidence_margin});
  decoder::Debouncer debounce({.change = debounce_options.debounce_windows,
                               .regrasp = debounce_options.regrasp_debounce_windows,
                               .onset = debounce_options.regrasp_onset_windows});
  std::set<int> gestures;
  int apart = 0;
  for (std::size_t i = 0; i < evidence_out.size(); ++i) {
    const DecoderOutput& e = evidence_out[i];
    if (e.gesture_valid) {
      evidence.update(e.probabilities.array().log().matrix());
      debounce.update(debounce_out[i].predicted);
    } else {
      evidence.interrupt();
    }
    EXPECT_EQ(e.gesture, evidence.current()) << "window " << i;
    EXPECT_EQ(debounce_out[i].gesture, debounce.current()) << "window " << i;
    gestures.insert(e.gesture);
    apart += e.gesture != debounce_out[i].gesture;
  }
  EXPECT_GE(gestures.size(), 2u) << "the session decides more than one gesture";
  EXPECT_GT(apart, 0) << "the two policies decide differently somewhere, so each comparison tells them apart";
}

TEST(Decoder, RefusesEvidenceOptionsOutOfRangeNamingThem) {
  DecoderOptions margin;
  margin.evidence_margin = -0.5;
  EXPECT_EQ(test::thrown_message<ConfigError>([&] { Decoder::from_file(kModel, margin); }),
            "DecoderOptions::evidence_margin is -0.5: 0 (none) or more nats");
  margin.evidence_margin = std::nan("");
  EXPECT_EQ(test::thrown_message<ConfigError>([&] { Decoder::from_file(kModel, margin); }),
            "DecoderOptions::evidence_margin is nan: 0 (none) or more nats");
  DecoderOptions restart;
  restart.evidence_restart_windows = -2;
  EXPECT_EQ(test::thrown_message<ConfigError>([&] { Decoder::from_file(kModel, restart); }),
            "DecoderOptions::evidence_restart_windows is -2: 0 (never) or more windows");
}

TEST(Decoder, HoldsPositionAndGripWhenAStreamStops) {
  io::Recording r = test::small_recording(2.0, 2);
  // The forearm IMU stops after 1 s.
  io::ImuStream& f = *r.forearm_imu;
  f.t.resize(400);
  f.quat.conservativeResize(400, 4);
  Decoder d = Decoder::from_file(kModel);
  const auto out = decode_all(d, r);
  bool saw_silent = false;
  Eigen::Vector3d held = Eigen::Vector3d::Zero();
  double grip = -1;
  for (const auto& o : out) {
    if (o.t < 0.95) continue;
    if (o.t > 1.0 + 0.1 + 0.0075) {  // past the watchdog (window ends beyond 1.1 s)
      EXPECT_FALSE(o.valid) << o.t;
      EXPECT_TRUE(o.flags & kGapInWindow);
      EXPECT_TRUE(o.flags & kForearmImuSilent) << describe_flags(o.flags);
      if (!saw_silent) {
        held = o.robot_position;
        grip = o.grip_force;
      }
      EXPECT_EQ(o.delta_p, Eigen::Vector3d::Zero());
      EXPECT_EQ(o.robot_position, held);
      EXPECT_EQ(o.grip_force, grip);
      saw_silent = true;
    }
  }
  EXPECT_TRUE(saw_silent);
  // The sEMG stops too: polling with the host time gives holds, one per step.
  DecoderOutput o;
  int holds = 0;
  for (double now = 2.2; now < 2.5; now += 0.001)
    while (d.poll(o, now)) {
      EXPECT_TRUE(o.flags & kEmgSilent);
      EXPECT_FALSE(o.valid);
      EXPECT_EQ(o.window, -1);
      ++holds;
    }
  EXPECT_NEAR(holds, 0.3 / 0.004, 3);  // step 8 samples at 2 kHz
}

TEST(Decoder, NoWindowIsLostWhenAStreamStopsBeforeTheEnd) {
  // The hand IMU ends at 1.5 s of 3 s: the windows after it still come out
  // (invalid), every one of them, none dropped from the output queue.
  io::Recording r = test::small_recording(3.0, 4);
  io::ImuStream& h = *r.hand_imu;
  h.t.resize(600);
  h.acc.conservativeResize(600, 3);
  h.gyro.conservativeResize(600, 3);
  h.quat.conservativeResize(600, 4);
  Decoder d = Decoder::from_file(kModel);
  const auto out = decode_all(d, r);
  const long expected = (long(r.emg->size()) - 15) / 8 + 1;
  ASSERT_EQ(long(out.size()), expected);
  EXPECT_EQ(d.stats().dropped_outputs, 0);
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].window, long(i));
  EXPECT_FALSE(out.back().valid);
  EXPECT_TRUE(out.back().flags & kHandImuSilent) << describe_flags(out.back().flags);
}

TEST(Decoder, RejectsAndCountsBadSamples) {
  Decoder d = Decoder::from_file(kModel);
  std::vector<float> x(8, 1.0f);
  d.push_emg(0.0, x);
  x[3] = std::numeric_limits<float>::quiet_NaN();
  d.push_emg(0.0005, x);
  x[3] = 1e9f;
  d.push_emg(0.0010, x);
  x[3] = 1.0f;
  d.push_emg(0.0005, x);                       // not after the last accepted sample... it is: 0.0005 > 0
  d.push_emg(0.0004, x);                       // out of order
  d.push_emg(0.0015, std::vector<float>(7));   // wrong channel count
  const Quatd not_unit = Quatd::from_unit_wxyz(2, 0, 0, 0);
  d.push_forearm_imu(0.0, not_unit);
  d.push_hand_imu(0.0, V(0, 0, 1e4), V::Zero());
  d.push_hand_imu(0.0, V(0, 0, 9.8), V(std::nan(""), 0, 0));
  EXPECT_EQ(d.stats().emg_samples, 2);
  EXPECT_EQ(d.stats().rejected_emg, 4);
  EXPECT_EQ(d.stats().rejected_forearm, 1);
  EXPECT_EQ(d.stats().rejected_hand, 2);
}

TEST(Decoder, CommandMovesWithTheHandButNoFasterThanTheLimit) {
  io::Recording r = test::small_recording(4.0, 3);
  // The hand reaches 0.6 m along world x in 1 s (peak speed 1.1 m/s) from t = 1 s, then holds.
  const sim::ReachHoldTrajectory reach({{V::Zero(), V::Zero(), 0.0, 1.0}, {V(0.6, 0, 0), V(0, 0, 0.3), 1.0, 2.0}});
  sim::ImuModel imu({}, 9);
  for (std::size_t k = 0; k < r.hand_imu->size(); ++k) {
    const auto reading = imu.read(reach.at(r.hand_imu->t[k]));
    const Eigen::Index i = Eigen::Index(k);
    r.hand_imu->acc.row(i) << reading.specific_force.x(), reading.specific_force.y(), reading.specific_force.z();
    r.hand_imu->gyro.row(i) << reading.gyro.x(), reading.gyro.y(), reading.gyro.z();
    const Quatd& q = reading.imuworld_q_body;
    r.hand_imu->quat.row(i) << q.w(), q.x(), q.y(), q.z();
  }
  DecoderOptions o;
  o.pose_detector = DetectorKind::shoe;
  o.pose_estimator = EstimatorKind::ekf;
  o.max_speed_m_s = 0.5;
  Decoder d(models::Model<float>::load(kModel), o);
  const auto out = decode_all(d, r);
  double prev_t = -1, hand_x = 0, robot_x = 0;
  for (const auto& w : out) {
    if (!w.valid) continue;
    if (prev_t >= 0) {
      EXPECT_LE(w.delta_p.norm(), 0.5 * (w.t - prev_t) + 1e-9);
    }
    prev_t = w.t;
    hand_x = w.hand_position.x();
    robot_x = w.robot_position.x();
  }
  // The EKF with SHOE follows most of the reach (SHOE takes its slow start and end for rest).
  EXPECT_GT(hand_x, 0.45);
  EXPECT_LT(hand_x, 0.65);
  // While the hand moves faster than 0.5 m/s the command is limited, and the
  // excess is not made up later: the robot never jumps.
  EXPECT_LT(robot_x, hand_x - 0.05);
  EXPECT_GT(robot_x, 0.3);
}

TEST(Decoder, PushAndPollAllocateNothingAfterWarmUp) {
  if (!MIDHMI_FULL_ALLOCATION_COUNT) GTEST_SKIP() << "malloc is owned by the sanitizer in this build";
  const io::Recording r = test::small_recording(2.0, 4);
  Decoder d = Decoder::from_file(kModel);
  DecoderOutput o;
  test::Pusher p{r};
  for (int i = 0; i < 3000; ++i) {  // warm-up: about a third of a second
    p.next(d);
    while (d.poll(o)) {
    }
  }
  long outputs = 0;
  test::AllocationCounter counter;
  while (p.next(d))
    while (d.poll(o)) ++outputs;
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(outputs, 200);
}

}  // namespace
}  // namespace midhmi
