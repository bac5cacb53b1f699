// train_model() in process: the normalisation method recorded in the
// metadata (percentiles keep one artefact from setting a channel's range),
// and LDA and the random forest scored on the same test windows as the
// network, in the metrics.
#include <gtest/gtest.h>

#include "midhmi/models/model_file.hpp"
#include "midhmi/train/baselines.hpp"
#include "midhmi/train/train_model.hpp"
#include "midhmi_test.hpp"
#include "small_train_config.hpp"
#include "synthetic_recordings.hpp"

namespace midhmi::train {
namespace {

using namespace synthetic;

TrainConfig small_config() { return small_adf_config(2, 1); }

TrainData data_with_artefact() {
  TrainData d;
  io::Recording r = active_channel_recording(kSegments, kNames, 3, 100.0, 1, "s1");
  r.emg->data(500, 1) = 1e5f;  // one artefact
  d.train.recordings = {r};
  d.train.sources = {"s1.h5"};
  d.test.recordings = {active_channel_recording(kSegments, kNames, 3, 100.0, 2, "s2")};
  d.test.sources = {"s2.h5"};
  return d;
}

TEST(TrainModel, TheNormalisationMethodIsRecordedAndPercentilesIgnoreAnArtefact) {
  const TrainData d = data_with_artefact();
  TrainConfig c = small_config();
  c.baselines = false;
  TrainedModel minmax = train_model(d, c);
  EXPECT_EQ(minmax.metadata.extra.at("normalisation").at("emg"), "min-max");
  c.norm_low_quantile = 0.001;
  c.norm_high_quantile = 0.999;
  TrainedModel robust = train_model(d, c);
  const auto& n = robust.metadata.extra.at("normalisation");
  EXPECT_EQ(n.at("emg"), "percentiles");
  EXPECT_DOUBLE_EQ(n.at("quantiles").at(0).get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(n.at("quantiles").at(1).get<double>(), 0.999);
  EXPECT_EQ(n.at("settling_samples"), 0);  // 100 Hz: no filters
  const auto range = [](TrainedModel& m) {
    const auto& e = m.adf->state_dict().at("adf.norm.emg_max");
    return double(e.tensor->value[1]);
  };
  EXPECT_EQ(range(minmax), 1e5);
  EXPECT_LT(range(robust), 200.0);  // the channel's sEMG, 2-60 uV of noise
  // The file loads as every model file does (the contract's buffers keep their meaning).
  test::TempDir dir("normalisation");
  robust.write(dir / "m.safetensors");
  const auto loaded = models::Model<float>::load(dir / "m.safetensors");
  EXPECT_EQ(loaded.metadata().extra.at("normalisation").at("emg"), "percentiles");
}

TEST(TrainModel, TheBaselinesAreScoredOnTheSameTestWindows) {
  const TrainData d = data_with_artefact();
  TrainConfig c = small_config();
  const TrainedModel m = train_model(d, c);
  ASSERT_TRUE(m.metrics.contains("baselines"));
  for (const char* name : {"LDA", "RF"}) {
    const auto& b = m.metrics.at("baselines").at(name);
    EXPECT_EQ(b.at("windows"), m.metrics.at("gesture").at("windows")) << name;
    EXPECT_GT(b.at("CA").get<double>(), 0.9) << name;  // the active channel is easy for them too
    EXPECT_EQ(b.at("per_recording").at("s2.h5").at("windows"), b.at("windows"));
  }
  c.baselines = false;
  EXPECT_FALSE(train_model(d, c).metrics.contains("baselines"));
}

TEST(TrainModel, TheBaselinesFitOnAtMostTheirShareOfTrainingWindows) {
  const TrainData d = data_with_artefact();
  TrainConfig c = small_config();
  c.baseline.max_train_windows = 0;  // all
  const auto all = train_model(d, c).metrics.at("baselines").at("LDA");
  const long n = all.at("train_windows").get<long>();
  ASSERT_GT(n, 40);
  ASSERT_LE(n, long(kBaselineWindowsBesideTraining));  // so the default fits on all of them too
  c.baseline.max_train_windows = std::size_t(n / 4);
  const auto part = train_model(d, c).metrics.at("baselines").at("LDA");
  EXPECT_EQ(part.at("train_windows").get<long>(), n / 4);
  EXPECT_EQ(part.at("windows"), all.at("windows"));  // scored on every test window still
  EXPECT_GT(part.at("CA").get<double>(), 0.9);  // a quarter, evenly spread, still has every class
}

TEST(SpreadWindows, KeepsWindowsEvenlyOverTheSplit) {
  std::vector<WindowRef> w(10);
  for (std::size_t i = 0; i < w.size(); ++i) w[i].window = i;
  const auto pick = [&](std::size_t max) {
    std::vector<std::size_t> out;
    for (const auto& r : spread_windows(w, max)) out.push_back(r.window);
    return out;
  };
  EXPECT_EQ(pick(4), (std::vector<std::size_t>{0, 2, 5, 7}));  // floor(i 10 / 4)
  EXPECT_EQ(pick(1), (std::vector<std::size_t>{0}));
  EXPECT_EQ(pick(0).size(), 10u);   // 0: all
  EXPECT_EQ(pick(10).size(), 10u);
  EXPECT_EQ(pick(99).size(), 10u);
}

}  // namespace
}  // namespace midhmi::train
