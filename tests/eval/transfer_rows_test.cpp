// The transfer evaluation's rows without training (3: the parent as it is,
// 5: the parent with the subject's BatchNorm statistics): on a subject whose
// electrodes are four times as strong as the parent person's, row 5
// recovers what row 3 loses, and both score every test window.
#include <gtest/gtest.h>

#include "../train/small_train_config.hpp"
#include "../train/synthetic_recordings.hpp"
#include "midhmi/eval/transfer_evaluation.hpp"
#include "midhmi_test.hpp"

namespace midhmi::eval {
namespace {

using namespace train::synthetic;

TEST(Transfer, StatisticsOfTheSubjectRecoverWhatTheParentAloneLoses) {
  test::TempDir dir("transfer-rows");
  train::TrainConfig c = small_adf_config(6, 2);
  c.baselines = false;
  c.adf.optimiser.lr = 1e-2;
  // Every session here: rest a fifth of the time, below the adaptation's
  // max_rest_share, so that row 5 sees every window in the parent's mix.
  const std::vector<Segment> segments = {{0, 1}, {1, 4}, {0, 1}, {2, 4}, {0, 1}, {1, 4}, {0, 1}, {2, 4}};
  train::TrainData d;
  d.train.recordings = {active_channel_recording(segments, kNames, 3, 100.0, 1, "training0")};
  d.train.sources = {"parent.h5"};
  train::train_model(d, c).write(dir.path() / "parent.safetensors");

  auto stronger = [&](std::uint64_t seed, const std::string& session) {
    io::Recording r = active_channel_recording(segments, kNames, 3, 100.0, seed, session);
    r.emg->data *= 4.0f;
    r.emg->data.col(0) *= 2.0f;
    return r;
  };
  BaselineSubject subject{"S1", stronger(2, "training0"), {stronger(3, "Test0")}};
  TransferSetup s;
  s.config = c;
  s.config.init = train::InitOptions{train::ParentModel::read(dir.path() / "parent.safetensors")};
  s.rows = {3, 5};
  s.classifiers = {"LDA"};
  const auto results = run_transfer({subject}, s);
  double row3 = -1, row5 = -1;
  for (const auto& r : results) {
    if (r.classifier == kPretrainedOnly) row3 = r.accuracy;
    if (r.classifier == kStatistics) row5 = r.accuracy;
    if (r.classifier == kPretrainedOnly || r.classifier == kStatistics) {
      EXPECT_GT(r.windows, 100u) << r.classifier;
    }
  }
  ASSERT_GE(row3, 0);
  ASSERT_GE(row5, 0);
  EXPECT_GT(row5, row3 + 0.2) << "row 3 " << row3 << ", row 5 " << row5;
}

}  // namespace
}  // namespace midhmi::eval
