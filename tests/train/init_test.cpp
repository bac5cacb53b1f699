// Starting from a trained model (`midhmi train --init`): the architecture,
// preprocessing and window come from the parent, its weights are the start,
// a frozen feature extraction keeps its bytes, the normalisation is fitted
// anew unless kept, the provenance names the parent by file name and
// SHA-256, and the adapted file loads in the Model class and the Decoder.
#include <gtest/gtest.h>

#include "midhmi/core/error.hpp"
#include "midhmi/core/sha256.hpp"
#include "midhmi/decoder.hpp"
#include "midhmi/train/parent_adaptation.hpp"
#include "midhmi/train/train_model.hpp"
#include "midhmi_test.hpp"
#include "small_train_config.hpp"
#include "synthetic_recordings.hpp"

namespace midhmi::train {
namespace {

using namespace synthetic;

TrainConfig small_config() {
  TrainConfig c = small_adf_config(4, 2);
  c.baselines = false;
  c.adf.optimiser.lr = 1e-2;
  return c;
}

TrainData data_of(const io::Recording& r, const std::string& name) {
  TrainData d;
  d.train.recordings = {r};
  d.train.sources = {name};
  return d;
}

class Init : public ::testing::Test {
 protected:
  void SetUp() override {
    // The parent learns on one person; the new user's amplitude is three times larger.
    TrainedModel parent = train_model(data_of(active_channel_recording(kSegments, kNames, 3, 100.0, 1), "p.h5"), small_config());
    parent.write(parent_path());
    user = active_channel_recording(kSegments, kNames, 3, 100.0, 2);
    user.emg->data *= 3.0f;
  }
  std::filesystem::path parent_path() const { return dir.path() / "parent.safetensors"; }
  InitOptions init(bool keep = false) const { return {ParentModel::read(parent_path()), keep}; }

  test::TempDir dir{"init"};
  io::Recording user;
};

std::map<std::string, std::vector<float>> tensors_of(const io::SafetensorsFile& f) {
  std::map<std::string, std::vector<float>> out;
  for (const auto& t : f.tensors())
    if (t.dtype == io::Dtype::F32) out[t.name] = f.values<float>(t.name);
  return out;
}

TEST_F(Init, AdaptingRefusesWhatDisagreesWithTheParentByTheCallersName) {
  const auto spell = [](const std::string& o) { return "--" + o; };
  const ParentModel parent = ParentModel::read(parent_path());
  const TrainConfig fixed = inherit_from_parent(TrainConfig{}, parent);
  TrainConfig c;
  c.kernel = fixed.kernel + 2;
  try {
    adapt_from_parent(c, parent, {}, {"kernel"}, spell, "--init parent.safetensors");
    FAIL() << "a kernel that differs from the parent's was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "--kernel " + std::to_string(fixed.kernel + 2) + " conflicts with --init parent.safetensors: the "
              "parent model has " + std::to_string(fixed.kernel) + " (the architecture, preprocessing and window come from the parent)");
  }
  // Not asked for: nothing to refuse (the parent's value is the one trained), and the request's rates.
  AdaptationRequest slow;
  slow.tensors = AdaptationRequest::Tensors::slow;
  slow.feature_lr_scale = 0.25;
  slow.keep_normalisation = true;
  adapt_from_parent(c, parent, slow, {}, spell, "p");
  EXPECT_EQ(c.adf.feature_lr_scale, 0.25);
  EXPECT_EQ(c.mcf.feature_lr_scale, 0.25);
  ASSERT_TRUE(c.init.has_value());
  EXPECT_TRUE(c.init->keep_normalisation);
  EXPECT_TRUE(c.init->align_electrodes);
  TrainConfig head;
  adapt_from_parent(head, parent, {AdaptationRequest::Tensors::head}, {}, spell, "p");
  EXPECT_EQ(head.adf.feature_lr_scale, 0.0);
  // Percentiles asked for replace the parent's recorded method; otherwise it is the parent's.
  TrainConfig q;
  q.norm_low_quantile = 0.01;
  q.norm_high_quantile = 0.99;
  adapt_from_parent(q, parent, {}, {"norm-percentiles"}, spell, "p");
  EXPECT_EQ(q.norm_low_quantile, 0.01);
  TrainConfig r = q;
  adapt_from_parent(r, parent, {}, {}, spell, "p");
  EXPECT_EQ(r.norm_low_quantile, fixed.norm_low_quantile);
  AdaptationRequest bad;
  bad.feature_lr_scale = 0;
  EXPECT_THROW(adapt_from_parent(r, parent, bad, {}, spell, "p"), ConfigError);
  EXPECT_THROW(adaptation_tensors("most"), ConfigError);
  EXPECT_EQ(adaptation_tensors("slow"), AdaptationRequest::Tensors::slow);
}

TEST_F(Init, TheArchitectureAndWindowAreTheParents) {
  TrainConfig asked;  // the defaults: dual fusion, kernel 5, 75 ms windows ...
  const TrainConfig c = inherit_from_parent(asked, init().parent);
  EXPECT_EQ(c.fusion, models::AdfFusion::emg_only);
  EXPECT_EQ(c.kernel, 3);
  EXPECT_EQ(c.fe_blocks, 1);
  EXPECT_EQ(c.hidden, 16);
  EXPECT_NEAR(c.timing.length_s, 0.2, 1e-12);
  EXPECT_NEAR(c.timing.step_s, 0.1, 1e-12);
  ASSERT_TRUE(c.preprocessing.has_value());
  EXPECT_TRUE(c.preprocessing->empty());  // 100 Hz: no filters
  asked.init = init();
  asked.train_force = asked.train_stationarity = false;
  asked.baselines = false;
  asked.adf.optimiser.epochs = 1;
  const TrainedModel m = train_model(data_of(user, "u.h5"), asked);
  EXPECT_EQ(m.metadata.networks.at("adf").at("kernel"), 3);
  EXPECT_EQ(m.metadata.window.length, 20);
}

TEST_F(Init, AFrozenFeatureExtractionKeepsItsBytesAndTheHeadLearns) {
  TrainConfig c = small_config();
  c.init = init();
  c.adf.feature_lr_scale = 0.0;
  TrainedModel m = train_model(data_of(user, "u.h5"), c);
  m.write(dir.path() / "adapted.safetensors");
  const auto before = tensors_of(io::SafetensorsFile::read(parent_path()));
  const io::SafetensorsFile file = io::SafetensorsFile::read(dir.path() / "adapted.safetensors");
  const auto after = tensors_of(file);
  int kept = 0, changed = 0;
  for (const auto& [name, v] : after) {
    if (AdfNetTrain<float>::is_feature_tensor(name)) {
      EXPECT_EQ(v, before.at(name)) << name;  // weights and BatchNorm statistics alike
      ++kept;
    } else if (name == "adf.fc1.weight" || name == "adf.fc2.bias") {
      EXPECT_NE(v, before.at(name)) << name;
      ++changed;
    }
  }
  EXPECT_GT(kept, 6);
  EXPECT_EQ(changed, 2);
  for (const auto& t : file.tensors()) {
    if (t.name.find("num_batches_tracked") != std::string::npos) {
      EXPECT_EQ(file.values<std::int64_t>(t.name), io::SafetensorsFile::read(parent_path()).values<std::int64_t>(t.name)) << t.name;
    }
  }
  // The normalisation was fitted on the new user: three times the parent's range.
  EXPECT_NEAR(after.at("adf.norm.emg_max")[0], 3.0f * before.at("adf.norm.emg_max")[0], 0.05f * 3.0f * before.at("adf.norm.emg_max")[0]);
}

TEST_F(Init, EverythingAdaptsAtFullRateAndKeptNormalisationIsTheParents) {
  TrainConfig c = small_config();
  c.init = init(true);
  const TrainedModel m = train_model(data_of(user, "u.h5"), c);
  TrainedModel copy = train_model(data_of(user, "u.h5"), c);
  EXPECT_EQ(m.metadata.extra.at("normalisation").at("from"), "the parent model");
  copy.write(dir.path() / "kept.safetensors");
  const auto before = tensors_of(io::SafetensorsFile::read(parent_path()));
  const auto after = tensors_of(io::SafetensorsFile::read(dir.path() / "kept.safetensors"));
  EXPECT_EQ(after.at("adf.norm.emg_min"), before.at("adf.norm.emg_min"));
  EXPECT_EQ(after.at("adf.norm.emg_max"), before.at("adf.norm.emg_max"));
  EXPECT_NE(after.at("adf.fe_emg.blocks.0.conv1.weight"), before.at("adf.fe_emg.blocks.0.conv1.weight"));
}

TEST_F(Init, TheProvenanceNamesTheParentAndTheFileLoadsInTheDecoder) {
  TrainConfig c = small_config();
  c.init = init();
  c.adf.feature_lr_scale = 0.1;
  TrainedModel m = train_model(data_of(user, "u.h5"), c);
  const auto& parent = m.metadata.extra.at("training").at("parent");
  EXPECT_EQ(parent.at("file"), "parent.safetensors");
  EXPECT_EQ(parent.at("sha256"), sha256_hex_of_file(parent_path()));
  EXPECT_EQ(parent.at("normalisation"), "fitted on the training recordings");
  EXPECT_DOUBLE_EQ(parent.at("feature_lr_scale").get<double>(), 0.1);
  const auto path = dir.path() / "adapted.safetensors";
  m.write(path);
  Decoder d = Decoder::from_file(path);
  std::vector<float> x(3);
  DecoderOutput out;
  int outputs = 0;
  for (int k = 0; k < 200; ++k) {
    for (int ch = 0; ch < 3; ++ch) x[std::size_t(ch)] = user.emg->data(k, ch);
    d.push_emg(user.emg->t[std::size_t(k)], x);
    while (d.poll(out)) {
      ++outputs;
      EXPECT_NEAR(out.probabilities.sum(), 1.0, 1e-5);
    }
  }
  EXPECT_GT(outputs, 10);
}

// The parent's person wearing the ring turned by one electrode: the parent
// is turned to match before it adapts (the rotation is in the provenance);
// worn as before, it stays as it is.
TEST_F(Init, AParentIsTurnedToTheRingRotationOfTheNewUser) {
  io::Recording person = active_channel_recording(kSegments, kNames, 3, 100.0, 1);
  person.emg->layout = "1x3";
  TrainConfig pc = small_config();
  pc.adf.optimiser.epochs = 8;
  train_model(data_of(person, "p.h5"), pc).write(dir.path() / "ring.safetensors");
  io::Recording turned = person;  // channel i now lies where channel i + 1 lay
  for (int c = 0; c < 3; ++c) turned.emg->data.col(c) = person.emg->data.col((c + 1) % 3);
  TrainConfig c = small_config();
  c.adf.optimiser.epochs = 1;
  c.adf.optimiser.lr = 1e-5;  // the adaptation barely moves: the rotation decides
  c.init = InitOptions{ParentModel::read(dir.path() / "ring.safetensors"), false};
  std::vector<std::string> notices;
  const auto rotation_of = [&](const io::Recording& r) {
    const TrainedModel m = train_model(data_of(r, "u.h5"), c);
    notices = m.notices;
    return m.metadata.extra.at("training").at("parent").value("electrode_rotation", -1);
  };
  EXPECT_EQ(rotation_of(turned), 1) << ::testing::PrintToString(notices);
  EXPECT_EQ(rotation_of(person), 0) << ::testing::PrintToString(notices);
  c.init->align_electrodes = false;
  EXPECT_EQ(rotation_of(turned), -1);  // not asked: no rotation recorded
}

TEST_F(Init, DataThatDoesNotFitTheParentIsRefusedByName) {
  TrainConfig c = small_config();
  c.init = init();
  const io::Recording four = active_channel_recording(kSegments, kNames, 4, 100.0, 3);
  try {
    train_model(data_of(four, "four.h5"), c);
    ADD_FAILURE() << "4 channels were adapted from a 3-channel parent";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("parent.safetensors"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("4"), std::string::npos) << e.what();
  }
  io::Recording other_rate = user;
  other_rate.emg->rate_hz = 200.0;
  EXPECT_THROW(train_model(data_of(other_rate, "rate.h5"), c), InputError);
  EXPECT_THROW(ParentModel::read(dir.path() / "absent.safetensors"), InputError);
}

}  // namespace
}  // namespace midhmi::train
