// Loading midhmi model files: a complete file with several networks, and
// every kind of mismatch named by tensor and file.
#include "midhmi/models/model_file.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "allocation_counter.hpp"
#include "fixture.hpp"
#include "midhmi_test.hpp"
#include "thrown_message.hpp"

MIDHMI_DEFINE_ALLOCATION_COUNTER

namespace midhmi::models {
namespace {

io::SafetensorsFile small_model() { return io::SafetensorsFile::read(test::fixtures_dir() / "model_small.safetensors"); }

// A copy of a file whose tensors and metadata pass through `edit` (which may
// change or drop a tensor by returning false).
struct EditableTensor {
  std::string name;
  io::Dtype dtype;
  std::vector<std::int64_t> shape;
  std::vector<std::uint8_t> bytes;
};
io::SafetensorsFile rewrite(const io::SafetensorsFile& in, const std::function<bool(EditableTensor&)>& edit,
                            const std::function<void(std::map<std::string, std::string>&)>& edit_metadata = {},
                            const std::vector<EditableTensor>& extra = {}) {
  io::SafetensorsWriter w;
  auto meta = in.metadata();
  if (edit_metadata) edit_metadata(meta);
  for (const auto& [k, v] : meta) w.set_metadata(k, v);
  for (const auto& t : in.tensors()) {
    EditableTensor e{t.name, t.dtype, t.shape, {t.bytes.begin(), t.bytes.end()}};
    if (edit(e)) w.add(e.name, e.dtype, e.shape, e.bytes);
  }
  for (const auto& e : extra) w.add(e.name, e.dtype, e.shape, e.bytes);
  return io::SafetensorsFile::parse(w.bytes(), "edited.safetensors");
}

std::string load_error(const io::SafetensorsFile& f) {
  return test::thrown_message([&] { Model<float>::from_file(f); }, "(loaded)");
}

TEST(ModelFile, LoadsEveryNetworkOfAFile) {
  auto m = Model<float>::from_file(small_model());
  ASSERT_NE(m.adf(), nullptr);
  EXPECT_EQ(m.adf()->config().fusion, AdfFusion::dual);
  EXPECT_EQ(m.adf()->classes(), 8);
  EXPECT_EQ(m.mcf_gestures(), (std::vector<std::string>{"CG", "SG"}));
  ASSERT_NE(m.mcf("SG"), nullptr);
  EXPECT_EQ(m.mcf("SG")->config().gesture, "SG");
  EXPECT_EQ(m.mcf("LP"), nullptr);
  EXPECT_NE(m.zupt(), nullptr);
  EXPECT_EQ(m.metadata().window.length, 15);
  EXPECT_EQ(m.metadata().window.step, 8);
  EXPECT_EQ(m.metadata().window.rate_hz, 2000.0);
  EXPECT_EQ(m.metadata().wrist, WristForm::relative);
  EXPECT_EQ(m.metadata().q_offset.wxyz(), Eigen::Vector4d(1, 0, 0, 0));
  EXPECT_TRUE(m.metadata().preprocessing.empty());
}

TEST(ModelFile, NamesTheFirstMissingTensor) {
  const auto f = rewrite(small_model(), [](EditableTensor& t) { return t.name != "mcf.SG.lstm.weight_hh_l0"; });
  EXPECT_EQ(load_error(f),
            "edited.safetensors: tensor 'mcf.SG.lstm.weight_hh_l0' is missing (expected F32 [64, 16] (network 'mcf.SG' config))");
}

TEST(ModelFile, NamesAMisshapedTensorAndWhereTheShapeComesFrom) {
  const auto f = rewrite(small_model(), [](EditableTensor& t) {
    if (t.name == "adf.fe_data.blocks.1.conv2.weight") {
      t.shape = {12, 12, 5, 1};  // same bytes, another shape
    }
    return true;
  });
  EXPECT_EQ(load_error(f), "edited.safetensors: tensor 'adf.fe_data.blocks.1.conv2.weight' has shape [12, 12, 5, 1], "
                           "expected [12, 12, 5] (network 'adf' config)");
}

TEST(ModelFile, NamesAWrongDtype) {
  const auto f = rewrite(small_model(), [](EditableTensor& t) {
    if (t.name == "zupt.fc2.bias") {
      t.dtype = io::Dtype::I32;  // 4-byte elements: same byte size
    }
    return true;
  });
  EXPECT_EQ(load_error(f), "edited.safetensors: tensor 'zupt.fc2.bias' has dtype I32, expected F32");
}

TEST(ModelFile, NamesAnUnexpectedTensor) {
  const float one = 1.0f;
  const auto bytes = reinterpret_cast<const std::uint8_t*>(&one);
  const auto f = rewrite(small_model(), [](EditableTensor&) { return true; }, {},
                         {{"mcf.CG.extra_gain", io::Dtype::F32, {1}, {bytes, bytes + 4}}});
  EXPECT_EQ(load_error(f), "edited.safetensors: unexpected tensor 'mcf.CG.extra_gain' (no network in __metadata__.midhmi has it)");
  // A network fixture carries its inputs and expected outputs: not a plain model file.
  const auto fixture = io::SafetensorsFile::read(test::fixtures_dir() / "zupt_mlp.safetensors");
  EXPECT_NE(load_error(fixture).find("unexpected tensor 'expected.f"), std::string::npos) << load_error(fixture);
}

TEST(ModelFile, AcceptsAndIgnoresNumBatchesTracked) {
  int dropped = 0;
  const auto f = rewrite(small_model(), [&](EditableTensor& t) {
    const bool nbt = t.name.ends_with("num_batches_tracked");
    dropped += nbt;
    return !nbt;
  });
  EXPECT_GT(dropped, 0);
  EXPECT_EQ(load_error(f), "(loaded)");
}

TEST(ModelFile, MetadataErrorsNameTheKey) {
  auto with_meta = [](std::function<void(std::string&)> edit) {
    return rewrite(small_model(), [](EditableTensor&) { return true; }, [&](std::map<std::string, std::string>& m) {
      if (edit) edit(m.at("midhmi"));
    });
  };
  auto replace = [](std::string from, std::string to) {
    return [from, to](std::string& s) {
      const auto at = s.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      s.replace(at, from.size(), to);
    };
  };
  EXPECT_EQ(load_error(rewrite(small_model(), [](EditableTensor&) { return true; },
                               [](std::map<std::string, std::string>& m) { m.erase("midhmi"); })),
            "edited.safetensors: no __metadata__ key 'midhmi': not a midhmi model file");
  EXPECT_NE(load_error(with_meta([](std::string& s) { s = "{\"format\": 1,"; })).find("is not valid JSON"), std::string::npos);
  EXPECT_EQ(load_error(with_meta(replace("\"format\":1", "\"format\":2"))),
            "edited.safetensors: __metadata__.midhmi: 'format' 2 is not supported (this library reads 1)");
  EXPECT_EQ(load_error(with_meta(replace("\"type\":\"stationarity_mlp\"", "\"type\":\"svm\""))),
            "edited.safetensors: __metadata__.midhmi: network 'zupt' has unknown type 'svm'");
  EXPECT_EQ(load_error(with_meta(replace("\"wrist\":\"relative\"", "\"wrist\":\"absolute\""))),
            "edited.safetensors: __metadata__.midhmi: unknown wrist form 'absolute' (expected 'relative' or 'paper')");
}

io::SafetensorsFile with_network_key(const std::string& network, const std::string& key, const nlohmann::json& value) {
  return rewrite(small_model(), [](EditableTensor&) { return true; }, [&](std::map<std::string, std::string>& m) {
    auto j = nlohmann::json::parse(m.at("midhmi"));
    j["networks"][network][key] = value;
    m["midhmi"] = j.dump();
  });
}

TEST(ModelFile, ConfigErrorsNameTheNetworkAndKey) {
  EXPECT_EQ(load_error(with_network_key("adf", "kernel", 4)),
            "edited.safetensors: network 'adf': 'kernel' must be odd so that windows keep their length (got 4)");
  EXPECT_EQ(load_error(with_network_key("adf", "fusion", "late")),
            "edited.safetensors: network 'adf': 'fusion' 'late' is not one of dual, data, feature, emg_only");
  EXPECT_EQ(load_error(with_network_key("mcf.SG", "lstm_hidden", "many")),
            "edited.safetensors: network 'mcf.SG': 'lstm_hidden' must be an integer");
  EXPECT_EQ(load_error(with_network_key("mcf.SG", "gesture", "CG")),
            "edited.safetensors: __metadata__.midhmi: network 'mcf.SG' has gesture \"CG\"");
  // A different config changes the expected shapes, and the tensors say so.
  EXPECT_EQ(load_error(with_network_key("adf", "hidden", 32)),
            "edited.safetensors: tensor 'adf.fc1.weight' has shape [16, 12], expected [32, 12] (network 'adf' config)");
}

TEST(ModelFile, MetadataRoundTrips) {
  auto m = Model<float>::from_file(small_model());
  const auto again = ModelMetadata::parse(m.metadata().to_json_string(), "again");
  EXPECT_EQ(again.networks, m.metadata().networks);
  EXPECT_EQ(again.window.length, m.metadata().window.length);
  EXPECT_EQ(again.wrist, m.metadata().wrist);
}

TEST(RealTime, NetworksAllocateNothingAfterPrepare) {
  if (!MIDHMI_FULL_ALLOCATION_COUNT) GTEST_SKIP() << "malloc is owned by the sanitizer in this build";
  const test::Fixture f("adf_dual_att_64ch_T150");
  AdfNet<float> adf(AdfConfig::from_json(f.midhmi()["networks"]["adf"]));
  adf.load(f.params(), "adf");
  adf.prepare(150);
  const nn::Mat<float> emg = nn::Mat<float>::Random(64, 150) * 100.0f, quat = nn::Mat<float>::Random(4, 150);
  nn::Vec<float> logits(adf.classes());
  auto m = Model<float>::from_file(small_model());
  McfNet<float>& mcf = *m.mcf("CG");
  mcf.prepare(15);
  const nn::Mat<float> emg8 = nn::Mat<float>::Random(8, 15), quat8 = nn::Mat<float>::Random(4, 15);
  StationarityMlp<float>& mlp = *m.zupt();
  ImuHistory history(8);
  for (int k = 0; k < 8; ++k) history.push_back(ImuSample{double(k), Eigen::Vector3d(0, 0, 9.8), Eigen::Vector3d::Zero()});
  adf.forward(emg, quat, logits);  // warm-up
  float sink = mcf.step(emg8, quat8);
  bool still = mlp.is_stationary(history);
  test::AllocationCounter counter;
  for (int i = 0; i < 5; ++i) {
    adf.forward(emg, quat, logits);
    adf.forward(emg.leftCols(100), quat.leftCols(100), logits);  // shorter windows reuse the buffers
    sink += mcf.step(emg8, quat8);
    still ^= mlp.is_stationary(history);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sink) && logits.allFinite());
  (void)still;
}

}  // namespace
}  // namespace midhmi::models
