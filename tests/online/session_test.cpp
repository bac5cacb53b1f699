// The session's merge, hold and playback, in process, on a hand-driven clock.
#include "midhmi/online/session.hpp"

#include <gtest/gtest.h>

#include <deque>

#include "midhmi/models/model_file.hpp"
#include "midhmi/online/recording_player.hpp"
#include "midhmi_test.hpp"
#include "small_session.hpp"
#include "thrown_message.hpp"

namespace midhmi::online {
namespace {

const std::filesystem::path kModel = test::fixtures_dir() / "model_small.safetensors";  // 8 channels, windows 15 / 8 at 2 kHz

struct Push {
  StreamRole role;
  double t;
};

// An input whose samples the test delivers by hand: deliver() makes them
// arrive at the next collect(); every push is logged.
class ScriptedInput final : public Input {
 public:
  ScriptedInput(StreamRole role, std::vector<Push>& log, const double& clock) : role_(role), log_(log), clock_(clock) {}
  void deliver(double t) { pending_.push_back(t); }
  void end() { ended_ = true; }

  StreamRole role() const noexcept override { return role_; }
  const std::string& name() const noexcept override { return name_; }
  long collect() override {
    const long n = long(pending_.size());
    queue_.insert(queue_.end(), pending_.begin(), pending_.end());
    pending_.clear();
    if (n > 0) last_ = clock_;
    return n;
  }
  bool empty() const noexcept override { return queue_.empty(); }
  double front_t() const noexcept override { return queue_.front(); }
  bool ended() const noexcept override { return ended_ && pending_.empty(); }
  double last_activity() const noexcept override { return last_; }
  bool has_data() const noexcept override { return last_ >= 0; }
  Pushed push_front(Decoder& d) noexcept override {
    const double t = queue_.front();
    queue_.pop_front();
    log_.push_back({role_, t});
    Pushed p;
    p.arrival = last_;
    switch (role_) {
      case StreamRole::emg: {
        const float x[8] = {1, -2, 3, -4, 5, -6, 7, -8};
        p.admission = d.push_emg(t, x);
        break;
      }
      case StreamRole::hand_imu: {
        const Quatd q;
        p.admission = d.push_hand_imu(t, Eigen::Vector3d(0, 0, 9.80665), Eigen::Vector3d::Zero(), &q);
        break;
      }
      case StreamRole::forearm_imu: p.admission = d.push_forearm_imu(t, Quatd()); break;
    }
    return p;
  }

 private:
  StreamRole role_;
  std::string name_ = "scripted";
  std::vector<Push>& log_;
  const double& clock_;
  std::deque<double> pending_, queue_;
  bool ended_ = false;
  double last_ = -1;
};

struct Rig {
  double clock = 0;
  std::vector<Push> log;
  Decoder decoder = Decoder::from_file(kModel);
  std::vector<DecoderOutput> outputs;
  CallbackSink sink{[this](const DecoderOutput& o, const CommandContext&) { outputs.push_back(o); }};
  std::unique_ptr<Session> session;
  ScriptedInput *emg = nullptr, *hand = nullptr, *forearm = nullptr;

  explicit Rig(double merge_wait_s = 0.1) {
    SessionOptions o;
    o.merge_wait_s = merge_wait_s;
    o.clock = [this] { return clock; };
    session = std::make_unique<Session>(decoder, o);
    for (auto [role, slot] : {std::pair{StreamRole::emg, &emg}, {StreamRole::hand_imu, &hand}, {StreamRole::forearm_imu, &forearm}}) {
      auto in = std::make_unique<ScriptedInput>(role, log, clock);
      *slot = in.get();
      session->add_input(std::move(in));
    }
    session->add_sink(sink);
  }
  void step() { session->step(std::chrono::milliseconds(0)); }
};

TEST(SessionMerge, PushesInTimeOrderAndOnEqualTimesInTheOrderTheStreamsWereAdded) {
  Rig rig;
  rig.emg->deliver(0.001);
  rig.emg->deliver(0.002);
  rig.emg->deliver(0.004);
  rig.hand->deliver(0.002);
  rig.hand->deliver(0.003);
  rig.forearm->deliver(0.002);
  rig.forearm->deliver(0.005);
  rig.emg->end();
  rig.hand->end();
  rig.forearm->end();
  rig.step();
  const std::vector<std::pair<StreamRole, double>> expected = {
      {StreamRole::emg, 0.001}, {StreamRole::emg, 0.002},     {StreamRole::hand_imu, 0.002},   {StreamRole::forearm_imu, 0.002},
      {StreamRole::hand_imu, 0.003}, {StreamRole::emg, 0.004}, {StreamRole::forearm_imu, 0.005}};
  ASSERT_EQ(rig.log.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(rig.log[i].role, expected[i].first) << "push " << i;
    EXPECT_EQ(rig.log[i].t, expected[i].second) << "push " << i;
  }
}

TEST(SessionMerge, WaitsForASilentStreamUpToTheMergeWaitThenGoesAhead) {
  Rig rig(0.1);
  rig.forearm->end();  // only the hand can still send something older
  for (int k = 0; k < 10; ++k) rig.emg->deliver(0.0005 * k);
  rig.step();
  EXPECT_TRUE(rig.log.empty()) << "the hand could still send an older sample";
  rig.clock = 0.099;
  rig.step();
  EXPECT_TRUE(rig.log.empty());
  rig.clock = 0.1;
  rig.step();
  EXPECT_EQ(rig.log.size(), 10u) << "past the wait the sEMG goes ahead";
  // The hand delivers again: it is waited for again.
  rig.hand->deliver(0.004);
  rig.emg->deliver(0.006);
  rig.step();
  ASSERT_EQ(rig.log.size(), 11u);  // the hand's sample (older than nothing queued of the others but 0.006)
  EXPECT_EQ(rig.log[10].role, StreamRole::hand_imu);
  rig.emg->deliver(0.0065);
  rig.step();
  EXPECT_EQ(rig.log.size(), 11u) << "the hand is silent again and has not been given up yet";
  rig.clock = 0.2;
  rig.step();
  EXPECT_EQ(rig.log.size(), 13u);
}

TEST(SessionMerge, AnEndedStreamIsNotWaitedFor) {
  Rig rig(10.0);
  rig.hand->end();
  rig.forearm->end();
  rig.emg->deliver(0.001);
  rig.step();
  EXPECT_EQ(rig.log.size(), 1u);
}

TEST(SessionReaders, TakeTheDecodersGapLimitAndLeaveTheReorderWindowToTheLink) {
  DecoderOptions o;
  o.max_gap_s = 0.125;
  Decoder d = Decoder::from_file(kModel.string(), o);
  Session s(d, {.merge_wait_s = 0.5});
  const ReaderConfig c = s.reader_config();
  EXPECT_EQ(c.max_gap_s, 0.125);
  EXPECT_EQ(c.emg_channels, 8);
  EXPECT_EQ(c.emg_rate_hz, 2000);
  EXPECT_EQ(c.reorder_window, 0u);  // the link's: 8 over UDP, 1 otherwise (the fault tests reorder over UDP)
  EXPECT_EQ(c.queue_samples, 2u * 2000 + 1024);  // two seconds at least
  EXPECT_EQ(d.options().max_gap_s, 0.125);
}

TEST(SessionHold, HoldsAtTheWindowRateWhenTheEmgStops) {
  Rig rig(0.0);
  // 0.2 s of every stream on the host clock, then the sEMG stops.
  for (int k = 0; k < 400; ++k) {
    rig.clock = k / 2000.0;
    rig.emg->deliver(rig.clock);
    if (k % 5 == 0) {
      rig.hand->deliver(rig.clock + 1e-4);
      rig.forearm->deliver(rig.clock + 1e-4);
    }
    rig.step();
  }
  const std::size_t windows = rig.outputs.size();
  ASSERT_GT(windows, 20u);
  for (const auto& o : rig.outputs) EXPECT_GE(o.window, 0);
  // Within the watchdog nothing happens: the last samples still wait for the IMUs.
  rig.clock = 0.2 + 0.09;
  rig.step();
  EXPECT_EQ(rig.outputs.size(), windows);
  // Past it they are given up (their window is invalid) and the command holds.
  rig.clock = 0.2 + 0.15;
  rig.step();
  ASSERT_GT(rig.outputs.size(), windows);
  const DecoderOutput& hold = rig.outputs.back();
  EXPECT_EQ(hold.window, -1);
  EXPECT_EQ(hold.t, 0.35);
  EXPECT_TRUE(hold.flags & kEmgSilent);
  EXPECT_FALSE(hold.valid);
  EXPECT_EQ(hold.grip_force, rig.outputs[rig.outputs.size() - 2].grip_force);
  EXPECT_EQ(hold.robot_position, rig.outputs[rig.outputs.size() - 2].robot_position);
  const std::size_t held = rig.outputs.size();
  rig.clock += 0.002;  // less than a window step (4 ms) later: no second hold
  rig.step();
  EXPECT_EQ(rig.outputs.size(), held);
  rig.clock += 0.002;
  rig.step();
  ASSERT_EQ(rig.outputs.size(), held + 1);
  EXPECT_EQ(rig.outputs.back().window, -1);
}

TEST(SessionPlayback, EqualsPushingTheRecordingByHand) {
  const io::Recording r = test::small_recording(1.5, 7);
  Decoder by_hand = Decoder::from_file(kModel);
  std::vector<DecoderOutput> expected;
  test::Pusher p{r};
  DecoderOutput o;
  while (p.next(by_hand))
    while (by_hand.poll(o)) expected.push_back(o);
  by_hand.flush();
  while (by_hand.poll(o)) expected.push_back(o);

  Decoder played = Decoder::from_file(kModel);
  std::vector<DecoderOutput> got;
  const long n = play_recording(played, r, [&](const DecoderOutput& out) { got.push_back(out); });
  ASSERT_EQ(long(got.size()), n);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].t, expected[i].t);
    EXPECT_EQ(got[i].window, expected[i].window);
    EXPECT_EQ(got[i].flags, expected[i].flags);
    EXPECT_TRUE((got[i].probabilities.array() == expected[i].probabilities.array()).all()) << "output " << i;
    EXPECT_EQ(got[i].hand_position, expected[i].hand_position);
    EXPECT_EQ(got[i].robot_position, expected[i].robot_position);
  }
}

TEST(SessionPlayback, ARecordingThatDoesNotFitTheModelIsRefusedByName) {
  io::Recording r = test::small_recording(0.5, 1);
  r.emg->data.conservativeResize(Eigen::NoChange, 6);
  Decoder d = Decoder::from_file(kModel);
  std::string message = test::thrown_message([&] {
    play_recording(
        d, r, [](const DecoderOutput &) {}, "s.h5");
  });
  EXPECT_NE(
      message.find("s.h5: stream 'emg' has 6 channels, the model reads 8"),
      std::string::npos)
      << message;
}

TEST(Decoder, ResetStartsANewSessionThatDecodesLikeAFreshDecoder) {
  const io::Recording r = test::small_recording(1.0, 3);
  Decoder fresh = Decoder::from_file(kModel), reused = Decoder::from_file(kModel);
  std::vector<DecoderOutput> a, b;
  play_recording(fresh, r, [&](const DecoderOutput& o) { a.push_back(o); });
  play_recording(reused, test::small_recording(0.7, 9), [](const DecoderOutput&) {});
  reused.reset();
  EXPECT_EQ(reused.stats().emg_samples, 0);
  play_recording(reused, r, [&](const DecoderOutput& o) { b.push_back(o); });
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t, b[i].t);
    EXPECT_TRUE((a[i].probabilities.array() == b[i].probabilities.array()).all()) << "output " << i;
    EXPECT_EQ(a[i].hand_position, b[i].hand_position);
    EXPECT_EQ(a[i].robot_position, b[i].robot_position);
    EXPECT_EQ(a[i].gesture, b[i].gesture);
  }
}

TEST(Decoder, WithoutAHandPoseTheGestureAndGripAreValidAlone) {
  const io::Recording r = test::small_recording(1.0, 4);
  DecoderOptions o;
  o.hand_pose = false;
  Decoder d(models::Model<float>::load(kModel), o);
  long outputs = 0, valid = 0;
  play_recording(d, r, [&](const DecoderOutput& out) {
    ++outputs;
    EXPECT_FALSE(out.has_pose);
    EXPECT_FALSE(out.pose_valid);
    EXPECT_EQ(out.flags & kNoPose, 0u);
    EXPECT_EQ(out.robot_position, Eigen::Vector3d::Zero()) << "no position target moves";
    EXPECT_EQ(out.valid, out.gesture_valid) << "validity is the gesture's and grip's alone";
    valid += out.valid;
  });
  EXPECT_GT(valid, outputs - 5);  // all but the windows before both IMUs cover the sEMG (the wrist quaternion)
  // With a pose expected, the same session's first windows wait for it.
  Decoder with_pose = Decoder::from_file(kModel);
  long no_pose = 0;
  play_recording(with_pose, r, [&](const DecoderOutput& out) { no_pose += (out.flags & kNoPose) != 0; });
  EXPECT_EQ(no_pose, 0) << "this session has a hand IMU, so its pose is there";
}

TEST(Decoder, PushesSayWhyASampleIsRejected) {
  Decoder d = Decoder::from_file(kModel);
  const float ok[8] = {}, nan[8] = {0, std::numeric_limits<float>::quiet_NaN()}, big[8] = {1e6f};
  const float six[6] = {};
  EXPECT_EQ(d.push_emg(0.1, ok), Admission::accepted);
  EXPECT_EQ(d.push_emg(0.1, ok), Admission::out_of_order);
  EXPECT_EQ(d.push_emg(0.2, six), Admission::wrong_channel_count);
  EXPECT_EQ(d.push_emg(0.2, nan), Admission::not_finite);
  EXPECT_EQ(d.push_emg(0.2, big), Admission::out_of_range);
  const Quatd q;
  EXPECT_EQ(d.push_hand_imu(0.1, Eigen::Vector3d(0, 0, 9.8), Eigen::Vector3d::Zero(), &q), Admission::accepted);
  EXPECT_EQ(d.push_hand_imu(0.2, Eigen::Vector3d(0, 0, 900), Eigen::Vector3d::Zero(), &q), Admission::out_of_range);
  const Quatd half = Quatd::from_unit_wxyz(0.5, 0, 0, 0);
  EXPECT_EQ(d.push_hand_imu(0.2, Eigen::Vector3d(0, 0, 9.8), Eigen::Vector3d::Zero(), &half), Admission::not_unit_quaternion);
  EXPECT_EQ(d.push_forearm_imu(0.1, half), Admission::not_unit_quaternion);
  EXPECT_EQ(d.stats().rejected_emg, 4);
  EXPECT_EQ(d.stats().rejected_hand, 2);
  EXPECT_EQ(d.stats().rejected_forearm, 1);
  EXPECT_EQ(to_string(Admission::out_of_order), "out_of_order");
}

}  // namespace
}  // namespace midhmi::online
