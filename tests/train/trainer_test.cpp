// The training loops in process, on small problems with known answers:
// ADF-Net learns which channel is active, the kept state is the best
// epoch's, the same seed and thread count give the same network, early
// stopping stops, and the force network's sequences and scaling come from
// the data as documented.
#include <gtest/gtest.h>

#include <cmath>

#include "midhmi/train/trainer.hpp"
#include "synthetic_recordings.hpp"

namespace midhmi::train {
namespace {

using namespace synthetic;

Dataset dataset_of(const std::vector<const io::Recording*>& train, const std::vector<const io::Recording*>& test = {}) {
  DatasetOptions o;
  o.align.need_wrist = false;
  o.timing = {0.2, 0.1};  // 20 samples every 10 at 100 Hz
  std::vector<std::string> sources;
  for (std::size_t i = 0; i < train.size() + test.size(); ++i) sources.push_back("r" + std::to_string(i) + ".h5");
  return build_dataset(train, {}, test, sources, o, 0.2);
}

models::AdfConfig small_adf(int channels) {
  models::AdfConfig c;
  c.emg_channels = channels;
  c.classes = kNames;
  c.kernel = 3;
  c.fe_blocks = 1;
  c.hidden = 16;
  c.attention = true;
  c.fusion = models::AdfFusion::emg_only;
  return c;
}

AdfTrainOptions adf_options(int epochs) {
  AdfTrainOptions o;
  o.optimiser.epochs = epochs;
  o.optimiser.batch = 16;
  o.optimiser.lr = 1e-2;
  return o;
}

double accuracy(AdfNetTrain<float>& net, const std::vector<SessionData>& split, const signal::WindowSamples& samples) {
  const auto windows = all_windows(split);
  const auto predicted = predict_adf(net, windows, samples);
  long right = 0;
  for (std::size_t i = 0; i < windows.size(); ++i) right += predicted[i] == windows[i].session->windows[windows[i].window].gesture;
  return double(right) / double(windows.size());
}

TEST(Trainer, AdfNetLearnsWhichChannelIsActiveAndKeepsItsBestEpoch) {
  const io::Recording train = active_channel_recording(kSegments, kNames, 3, 100.0, 1, "s1");
  const io::Recording test = active_channel_recording(kSegments, kNames, 3, 100.0, 2, "s2");
  const Dataset d = dataset_of({&train}, {&test});
  AdfNetTrain<float> net(small_adf(3), 11);
  ThreadPool pool(2);
  std::vector<EpochReport> epochs;
  const NetworkReport rep = train_adf(net, d, adf_options(20), pool, 5, [&](const EpochReport& r) { epochs.push_back(r); });
  ASSERT_EQ(epochs.size(), 20u);
  EXPECT_EQ(epochs.back().metric, "CA");
  EXPECT_EQ(rep.train_items, long(all_windows(d.train).size()));
  EXPECT_EQ(rep.val_items, long(all_windows(d.validation).size()));
  // The best epoch is the first with the highest validation CA, and its
  // state is the one kept.
  double best = -1;
  int best_epoch = -1;
  for (const auto& e : epochs)
    if (e.val_metric > best) {
      best = e.val_metric;
      best_epoch = e.epoch - 1;
    }
  EXPECT_EQ(rep.best_epoch, best_epoch);
  EXPECT_DOUBLE_EQ(rep.best_val_metric, best);
  EXPECT_DOUBLE_EQ(accuracy(net, d.validation, d.samples), best);
  EXPECT_GE(best, 0.95);
  EXPECT_GE(accuracy(net, d.test, d.samples), 0.9);  // another session of the same problem
}

TEST(Trainer, SameSeedAndThreadsGiveTheSameNetworkAnotherSeedAnother) {
  const io::Recording train = active_channel_recording(kSegments, kNames, 3, 100.0, 3);
  const Dataset d = dataset_of({&train});
  auto run = [&](std::uint64_t seed) {
    AdfNetTrain<float> net(small_adf(3), 7);
    ThreadPool pool(2);
    train_adf(net, d, adf_options(2), pool, seed);
    std::vector<float> values;
    for (const auto& e : net.state_dict().entries())
      if (e.tensor) values.insert(values.end(), e.tensor->value.data(), e.tensor->value.data() + e.tensor->value.size());
    return values;
  };
  const auto a = run(1), b = run(1), c = run(2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Trainer, EarlyStoppingEndsAfterPatienceEpochsWithoutImprovement) {
  // A rate too small to move a float: the validation CA of the first epoch
  // is never bettered.
  const io::Recording r = active_channel_recording(kSegments, kNames, 3, 100.0, 4);
  const Dataset d = dataset_of({&r});
  AdfNetTrain<float> net(small_adf(3), 1);
  AdfTrainOptions o = adf_options(10);
  o.optimiser.lr = 1e-12;
  o.optimiser.min_lr = 0;
  o.optimiser.patience = 2;
  std::vector<double> val;
  const NetworkReport rep = train_adf(net, d, o, serial_pool(), 1, [&](const EpochReport& e) { val.push_back(e.val_metric); });
  ASSERT_EQ(val.size(), 3u);
  EXPECT_EQ(val[1], val[0]);
  EXPECT_EQ(val[2], val[0]);
  EXPECT_EQ(rep.best_epoch, 0);
}

TEST(Trainer, ForceSequencesAreConsecutiveWindowsOfOneGesture) {
  const io::Recording r = active_channel_recording(kSegments, kNames, 3, 100.0, 5);
  const Dataset d = dataset_of({&r});
  for (int g = 1; g <= 2; ++g) {
    const auto seqs = gesture_sequences(d.train, g, 4);
    // Each 2 s grasp keeps 14 training windows (tails held out): three
    // sequences of 4; two grasps of each gesture.
    EXPECT_EQ(seqs.size(), 6u) << "gesture " << g;
    for (const auto& s : seqs) {
      ASSERT_EQ(s.size(), 4u);
      for (std::size_t i = 0; i < s.size(); ++i) {
        const signal::Window& w = s[i].session->windows[s[i].window];
        EXPECT_EQ(w.gesture, g);
        if (i) {
          EXPECT_EQ(w.first, s[i - 1].session->windows[s[i - 1].window].first + 10);
        }
      }
    }
  }
}

TEST(Trainer, ForceScalingComesFromTheTrainingTargets) {
  const io::Recording r = active_channel_recording(kSegments, kNames, 3, 100.0, 6);
  const Dataset d = dataset_of({&r});
  models::McfConfig c;
  c.gesture = "A";
  c.emg_channels = 3;
  c.kernel = 3;
  c.fe_blocks = 1;
  c.temporal_kernel = 3;
  c.lstm_hidden = 4;
  c.fusion = models::McfFusion::emg_only;
  McfNetTrain<float> net(c, 2);
  McfTrainOptions o;
  o.optimiser.epochs = 1;
  o.sequence = 4;
  const NetworkReport rep = train_mcf(net, d, 1, o, serial_pool(), 3);
  double mean = 0, sq = 0;
  long n = 0;
  for (const auto& s : gesture_sequences(d.train, 1, 4))
    for (const auto& w : s) {
      const double f = w.session->windows[w.window].force;
      mean += f;
      sq += f * f;
      ++n;
    }
  mean /= double(n);
  const double sd = std::sqrt(sq / double(n) - mean * mean);
  EXPECT_EQ(rep.train_items, n);
  const auto state = net.state_dict();
  EXPECT_NEAR(state.at("mcf.A.norm.force_offset").tensor->value[0], mean, 1e-5);
  EXPECT_NEAR(state.at("mcf.A.norm.force_scale").tensor->value[0], std::max(1.0, sd), 1e-5);
}

}  // namespace
}  // namespace midhmi::train
