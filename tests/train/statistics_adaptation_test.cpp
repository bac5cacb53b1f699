// Adapting a model to a new user without labels (train::adapt_statistics):
// only ADF-Net's BatchNorm statistics change, the first one's mean is the
// mean of its convolution's output over the user's windows, labels are not
// read, adapting again changes nothing, the file loads in the Decoder and
// recognises the user better, and bad input is refused by name.
#include <gtest/gtest.h>

#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/core/sha256.hpp"
#include "midhmi/decoder.hpp"
#include "midhmi/train/statistics_adaptation.hpp"
#include "midhmi_test.hpp"
#include "small_train_config.hpp"
#include "synthetic_recordings.hpp"
#include "thrown_message.hpp"

namespace midhmi::train {
namespace {

using namespace synthetic;

constexpr int kChannels = 3;
constexpr double kRate = 100.0;
// 16 s at 100 Hz in 0.2 s windows every 0.1 s: 159 windows, three batches of 53.
constexpr int kWindows = 159, kBatch = 53;

class StatisticsAdaptationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    TrainConfig c = small_adf_config(6, 2);
    c.baselines = false;
    c.adf.optimiser.lr = 1e-2;
    c.train_force = true;  // MCF-Nets too: they must come through untouched
    c.mcf.optimiser.epochs = 1;
    TrainData d;
    d.train.recordings = {active_channel_recording(kSegments, kNames, kChannels, kRate, 1)};
    d.train.sources = {"parent_person.h5"};
    TrainedModel parent = train_model(d, c);
    parent.write(parent_path());
    // The new user: every electrode's signal four times as strong, the first eight times.
    user.recordings = {active_channel_recording(kSegments, kNames, kChannels, kRate, 2)};
    user.sources = {"user.h5"};
    io::EmgStream& e = *user.recordings[0].emg;
    e.data *= 4.0f;
    e.data.col(0) *= 2.0f;
  }
  std::filesystem::path parent_path() const { return dir.path() / "parent.safetensors"; }
  ParentModel parent() const { return ParentModel::read(parent_path()); }
  // Every window: the fixture is half rest, more than max_rest_share lets
  // through by default (that is tested on its own below).
  StatisticsAdaptationOptions options() const {
    StatisticsAdaptationOptions o;
    o.batch = kBatch;
    o.threads = 2;
    o.max_rest_share = 0.99;
    return o;
  }
  io::SafetensorsFile adapted(const ParentModel& p, const RecordingSet& r) const {
    return io::SafetensorsFile::parse(adapt_statistics(p, r, options()).file.bytes(), "adapted");
  }

  test::TempDir dir{"statistics_adaptation"};
  RecordingSet user;
};

// Every part, in the message of the E that f() throws.
template <class E, class F>
void expect_refusal(F&& f, const std::vector<std::string>& parts) {
  const std::string m = test::thrown_message<E>(f, "(nothing thrown)");
  for (const auto& part : parts) EXPECT_NE(m.find(part), std::string::npos) << "'" << part << "' not in: " << m;
}

bool is_adf_statistic(const std::string& name) {
  return name.rfind("adf.", 0) == 0 && (name.ends_with(".running_mean") || name.ends_with(".running_var") ||
                                        name.ends_with(".num_batches_tracked"));
}

std::vector<std::uint8_t> bytes_of(const io::TensorView& t) { return {t.bytes.begin(), t.bytes.end()}; }

TEST_F(StatisticsAdaptationTest, OnlyAdfNetsBatchNormStatisticsChange) {
  const ParentModel p = parent();
  const StatisticsAdaptation a = adapt_statistics(p, user, options());
  EXPECT_EQ(a.windows, kWindows);
  EXPECT_EQ(a.batchnorms, 2);  // one residual block: bn1, bn2
  EXPECT_NEAR(a.seconds, 16.0, 1e-9);
  const io::SafetensorsFile f = io::SafetensorsFile::parse(a.file.bytes(), "adapted");
  ASSERT_EQ(f.tensors().size(), p.file.tensors().size());
  int statistics = 0, kept = 0, mcf = 0;
  for (const io::TensorView& t : p.file.tensors()) {
    const io::TensorView& u = f.at(t.name);
    EXPECT_EQ(u.dtype, t.dtype) << t.name;
    EXPECT_EQ(u.shape, t.shape) << t.name;
    if (is_adf_statistic(t.name)) {
      if (!t.name.ends_with(".num_batches_tracked")) {
        EXPECT_NE(bytes_of(u), bytes_of(t)) << t.name;
      }
      ++statistics;
    } else {
      EXPECT_EQ(bytes_of(u), bytes_of(t)) << t.name;  // weights, normalisation, MCF-Nets: byte for byte
      ++kept;
      mcf += t.name.rfind("mcf.", 0) == 0;
    }
  }
  EXPECT_EQ(statistics, 6);
  EXPECT_GT(mcf, 0);
  EXPECT_GT(kept, 20);
}

TEST_F(StatisticsAdaptationTest, TheFirstMeanIsThatOfItsConvolutionOverTheUsersWindows) {
  const io::SafetensorsFile f = adapted(parent(), user);
  // bn1 follows conv1 of the first residual block; its input is the sEMG
  // min-max normalised with the parent's range, each window zero-padded by
  // kernel / 2 samples on either side.
  const auto w = f.values<double>("adf.fe_emg.blocks.0.conv1.weight");  // [out, in, k]
  const auto b = f.values<double>("adf.fe_emg.blocks.0.conv1.bias");
  const auto lo = f.values<double>("adf.norm.emg_min"), hi = f.values<double>("adf.norm.emg_max");
  const int k = 3, length = 20, step = 10, pad = k / 2;
  const io::Rows<float>& x = user.recordings[0].emg->data;
  std::vector<double> mean(kChannels, 0.0);
  long n = 0;
  for (int first = 0; first + length <= int(x.rows()); first += step)
    for (int t = 0; t < length; ++t, ++n)
      for (int o = 0; o < kChannels; ++o) {
        double y = b[std::size_t(o)];
        for (int c = 0; c < kChannels; ++c)
          for (int j = 0; j < k; ++j) {
            const int s = t + j - pad;
            if (s < 0 || s >= length) continue;
            const double v = (double(x(first + s, c)) - lo[std::size_t(c)]) / (hi[std::size_t(c)] - lo[std::size_t(c)]);
            y += w[std::size_t((o * kChannels + c) * k + j)] * v;
          }
        mean[std::size_t(o)] += y;
      }
  ASSERT_EQ(n, long(kWindows) * length);
  const auto running = f.values<double>("adf.fe_emg.blocks.0.bn1.running_mean");
  for (int o = 0; o < kChannels; ++o)
    EXPECT_NEAR(running[std::size_t(o)], mean[std::size_t(o)] / double(n), 1e-4 * (1 + std::abs(mean[std::size_t(o)] / double(n))))
        << "channel " << o;
}

TEST_F(StatisticsAdaptationTest, LabelsAreNotReadAndAdaptingAgainChangesNothing) {
  const ParentModel p = parent();
  const io::SafetensorsFile labelled = adapted(p, user);
  RecordingSet unlabelled = user;
  unlabelled.recordings[0].labels.reset();
  unlabelled.recordings[0].force.reset();
  const io::SafetensorsFile plain = adapted(p, unlabelled);
  // Training-mode forwards normalise by each batch's own statistics, so the
  // parent's statistics do not enter: adapting the adapted file gives the same.
  const auto path = dir.path() / "once.safetensors";
  adapt_statistics(p, user, options()).file.write(path);
  const io::SafetensorsFile twice = adapted(ParentModel::read(path), user);
  for (const io::TensorView& t : labelled.tensors()) {
    EXPECT_EQ(bytes_of(plain.at(t.name)), bytes_of(t)) << t.name;
    if (!t.name.ends_with(".num_batches_tracked")) {
      EXPECT_EQ(bytes_of(twice.at(t.name)), bytes_of(t)) << t.name;
    }
  }
}

TEST_F(StatisticsAdaptationTest, TheProvenanceNamesTheParentAndTheRecordings) {
  const ParentModel p = parent();
  const auto path = dir.path() / "adapted.safetensors";
  adapt_statistics(p, user, options()).file.write(path);
  const ParentModel a = ParentModel::read(path);
  const nlohmann::json& s = a.metadata.extra.at("statistics_adaptation");
  EXPECT_EQ(s.at("parent").at("file"), "parent.safetensors");
  EXPECT_EQ(s.at("parent").at("sha256"), sha256_hex_of_file(parent_path()));
  EXPECT_EQ(s.at("recordings"), nlohmann::json::array({"user.h5"}));
  EXPECT_EQ(s.at("windows"), kWindows);
  EXPECT_EQ(s.at("networks"), nlohmann::json::array({"adf"}));
  // The parent's own provenance and everything the Decoder reads are kept.
  EXPECT_EQ(a.metadata.extra.at("training"), p.metadata.extra.at("training"));
  EXPECT_EQ(a.metadata.networks, p.metadata.networks);
  EXPECT_EQ(a.metadata.window.length, p.metadata.window.length);
}

// The share of a recording's windows whose arg-max is the label at the
// window's centre, through a model's Decoder fed sample by sample.
double decoder_ca(const std::filesystem::path& model, const io::Recording& r) {
  Decoder d = Decoder::from_file(model);
  std::vector<float> x(kChannels);
  DecoderOutput out;
  long right = 0, n = 0;
  for (std::size_t k = 0; k < r.emg->size(); ++k) {
    for (int c = 0; c < kChannels; ++c) x[std::size_t(c)] = r.emg->data(Eigen::Index(k), c);
    d.push_emg(r.emg->t[k], x);
    while (d.poll(out)) {
      const double centre = out.t - 0.1;
      if (centre < 0 || !out.gesture_valid) continue;
      right += out.predicted == r.labels->at(centre);
      ++n;
    }
  }
  return n ? double(right) / double(n) : 0.0;
}

TEST_F(StatisticsAdaptationTest, TheAdaptedFileLoadsInTheDecoderAndRecognisesTheUserBetter) {
  const auto path = dir.path() / "adapted.safetensors";
  adapt_statistics(parent(), user, options()).file.write(path);
  // Another recording of the same user (another seed): not the one adapted on.
  io::Recording later = active_channel_recording(kSegments, kNames, kChannels, kRate, 3);
  later.emg->data *= 4.0f;
  later.emg->data.col(0) *= 2.0f;
  // The same recording at the parent person's strength: what the parent does for a user like its own.
  const io::Recording unscaled = active_channel_recording(kSegments, kNames, kChannels, kRate, 3);
  const double as_trained = decoder_ca(parent_path(), later), adapted_ca = decoder_ca(path, later),
               own_kind = decoder_ca(parent_path(), unscaled);
  EXPECT_GT(adapted_ca, as_trained + 0.2) << "parent " << as_trained << ", adapted " << adapted_ca;
  EXPECT_GT(adapted_ca, own_kind - 0.05) << "adapted " << adapted_ca << ", the parent on a user like its own " << own_kind;
}

// Rest beyond max_rest_share (as the parent reads the windows) is left
// out: rest kept = floor(share / (1 - share) x the active windows).
TEST_F(StatisticsAdaptationTest, RestBeyondItsShareIsLeftOut) {
  const ParentModel p = parent();
  StatisticsAdaptationOptions o = options();
  o.max_rest_share = 0.3;
  o.batch = 8;
  const StatisticsAdaptation a = adapt_statistics(p, user, o);
  EXPECT_GT(a.rest_share, 0.4);  // rest, A, rest, B, ... 2 s each: half the windows are rest
  const long rest = std::lround(a.rest_share * kWindows), active = kWindows - rest;
  const long rest_kept = long(std::floor(0.3 / 0.7 * double(active)));
  EXPECT_EQ(a.rest_left_out, rest - rest_kept);
  EXPECT_EQ(a.windows, (active + rest_kept) / 8 * 8);
  const nlohmann::json s = nlohmann::json::parse(a.file.bytes().size() ? io::SafetensorsFile::parse(a.file.bytes(), "a")
                                                                              .metadata()
                                                                              .at("midhmi")
                                                                        : std::string("{}"))
                               .at("statistics_adaptation");
  EXPECT_DOUBLE_EQ(s.at("max_rest_share").get<double>(), 0.3);
  EXPECT_NEAR(s.at("rest_share").get<double>(), a.rest_share, 1e-12);
}

// Adapted on rest alone, a network centres on rest and reads it as grasps:
// a recording whose sEMG barely varies is refused.
TEST_F(StatisticsAdaptationTest, ASessionAtRestThroughoutIsRefused) {
  // Rest alone, every channel the same low noise: the windows' RMS barely varies.
  RecordingSet resting = user;
  resting.recordings = {active_channel_recording({{0, 16}}, kNames, kChannels, kRate, 4)};
  resting.recordings[0].emg->data.col(0) *= 0.1f;  // the generator's rest drives channel 0 (amplitude 20, the others 2)
  expect_refusal<InputError>([&] { adapt_statistics(parent(), resting, options()); },
                             {"user.h5", "barely varies", "record the user making the grasps"});
}

TEST_F(StatisticsAdaptationTest, BadInputIsRefusedByName) {
  const ParentModel p = parent();
  RecordingSet wrong = user;
  wrong.recordings[0].emg->data.conservativeResize(Eigen::NoChange, 2);
  expect_refusal<InputError>([&] { adapt_statistics(p, wrong, options()); }, {"user.h5", "2 sEMG channels", "reads 3"});
  RecordingSet short_one = user;
  io::EmgStream& e = *short_one.recordings[0].emg;
  e.data.conservativeResize(300, Eigen::NoChange);
  e.t.resize(300);
  short_one.recordings[0].labels.reset();
  short_one.recordings[0].force.reset();
  expect_refusal<InputError>([&] { adapt_statistics(p, short_one, options()); }, {"29 complete windows", "user.h5", "at least 106"});
  RecordingSet none = user;
  none.recordings[0].emg.reset();
  expect_refusal<InputError>([&] { adapt_statistics(p, none, options()); }, {"user.h5", "no sEMG"});
  expect_refusal<InputError>([&] { adapt_statistics(p, RecordingSet{}, options()); }, {"no recordings"});
  StatisticsAdaptationOptions one = options();
  one.batch = 1;
  expect_refusal<ConfigError>([&] { adapt_statistics(p, user, one); }, {"batch", "two or more"});
  StatisticsAdaptationOptions all_rest = options();
  all_rest.max_rest_share = 1.0;
  expect_refusal<ConfigError>([&] { adapt_statistics(p, user, all_rest); }, {"max_rest_share", "below 1"});
}

}  // namespace
}  // namespace midhmi::train
