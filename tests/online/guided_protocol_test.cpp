// A guided recording's protocol and its cues: parsing with named errors,
// the cue sequence, the labels a schedule gives (exact, contiguous), and
// the pause when a stream drops out.
#include <gtest/gtest.h>

#include "midhmi/core/error.hpp"
#include "midhmi/io/myo_dataset.hpp"
#include "midhmi/models/default_model.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi/online/guided_protocol.hpp"
#include "midhmi_test.hpp"
#include "thrown_message.hpp"

namespace midhmi::online {
namespace {

using S = ConsoleCue::State;

GuidedProtocol two_grasps() {
  return GuidedProtocol::parse(R"({"name":"t","gestures":["CG","SG"],"repetitions":2,"hold_s":1,"rest_s":0.5,"lead_in_s":2})", "t.json");
}

TEST(GuidedProtocol, ParsesAndDerivesClassesAndDuration) {
  const GuidedProtocol p = two_grasps();
  EXPECT_EQ(p.name, "t");
  EXPECT_EQ(p.rest, "Re");
  EXPECT_EQ(p.classes(), (std::vector<std::string>{"Re", "CG", "SG"}));
  EXPECT_EQ(p.holds(), 4);
  EXPECT_DOUBLE_EQ(p.duration_s(), 2 + 4 * 1.5);
  // What a recording's notes keep reads back the same.
  const GuidedProtocol q = GuidedProtocol::parse(p.to_json(), "notes");
  EXPECT_EQ(q.gestures, p.gestures);
  EXPECT_EQ(q.repetitions, 2);
  EXPECT_DOUBLE_EQ(q.rest_s, 0.5);
}

TEST(GuidedProtocol, ErrorsNameTheFileAndTheField) {
  const auto msg = [](const std::string& text) { return test::thrown_message<InputError>([&] { GuidedProtocol::parse(text, "p.json"); }); };
  EXPECT_EQ(msg("{\"name\": x}"), "p.json: not a JSON protocol (byte 10)");
  EXPECT_EQ(msg(R"({"name":"x","gestures":["CG"],"hold_s":1e999})"), "p.json: a number out of range") << "found by fuzz_protocol";
  EXPECT_EQ(msg(R"({"gestures":["CG"]})"), "p.json: protocol field 'name' is missing");
  EXPECT_EQ(msg(R"({"name":"x"})"), "p.json: protocol field 'gestures' is missing");
  EXPECT_EQ(msg(R"({"name":"x","gestures":[]})"), "p.json: protocol field 'gestures' must be a non-empty array of class names");
  EXPECT_EQ(msg(R"({"name":"x","gestures":["CG","CG"]})"), "p.json: protocol field 'gestures'[1] repeats 'CG' (use 'repetitions')");
  EXPECT_EQ(msg(R"({"name":"x","gestures":["Re"]})"), "p.json: protocol field 'gestures'[0] is the rest class 'Re'");
  EXPECT_EQ(msg(R"({"name":"x","gestures":["CG"],"repetitions":0})"), "p.json: protocol field 'repetitions' must be an integer 1..1000");
  EXPECT_NE(msg(R"({"name":"x","gestures":["CG"],"hold_s":-1})").find("'hold_s' = -1 is outside"), std::string::npos);
  EXPECT_EQ(msg(R"({"name":"x","gestures":["CG"],"rest_s":"3"})"), "p.json: protocol field 'rest_s' must be a number of seconds");
  EXPECT_EQ(test::thrown_message<InputError>([] { GuidedProtocol::load("/nonexistent/p.json"); }),
            "/nonexistent/p.json: cannot read the protocol file");
}

TEST(GuidedProtocol, TheCuesAreTheLeadInThenEachHoldAndItsRest) {
  const auto cues = cue_sequence(two_grasps());
  ASSERT_EQ(cues.size(), 9u);
  EXPECT_EQ(cues[0].kind, S::lead_in);
  EXPECT_DOUBLE_EQ(cues[0].duration_s, 2.0);
  const int labels[] = {0, 1, 0, 2, 0, 1, 0, 2, 0};
  for (std::size_t i = 0; i < cues.size(); ++i) {
    EXPECT_EQ(cues[i].label, labels[i]) << i;
    if (i > 0) {
      EXPECT_EQ(cues[i].kind, i % 2 ? S::hold : S::rest) << i;
      EXPECT_EQ(cues[i].hold, int(i + 1) / 2) << i;
    }
  }
}

TEST(GuidedProtocol, TheShippedProtocolsNameTheirModelsClasses) {
  const GuidedProtocol paper = GuidedProtocol::load(test::source_dir() / "protocols/paper-grasps.json");
  auto model = models::Model<float>::load(models::default_model_for(64));
  EXPECT_EQ(paper.classes(), model.adf()->config().classes) << "one cycle of the paper's grasps labels every class of the default model";
  const GuidedProtocol myo = GuidedProtocol::load(test::source_dir() / "protocols/myo-dataset.json");
  EXPECT_EQ(myo.classes(), io::myo_dataset_gestures());
  EXPECT_NEAR(paper.duration_s(), 54, 1e-9);
  // By name, as `midhmi record --protocol paper-grasps` finds it.
  EXPECT_EQ(GuidedProtocol::find("paper-grasps").to_json(), paper.to_json());
  EXPECT_EQ(GuidedProtocol::find("myo-dataset").gestures, myo.gestures);
  EXPECT_NE(test::thrown_message<InputError>([] { GuidedProtocol::find("no-such-protocol"); })
                .find("protocol 'no-such-protocol' (no such file, nor a shipped protocol) not found (looked in "),
            std::string::npos);
}

// Runs a schedule in 20 ms steps; `ok(t)` says whether the streams deliver
// at t (their data then reach t).
double g_data_until = -1e300;
void run(CueSchedule& s, double from, double to, const std::function<bool(double)>& ok) {
  for (double t = from; t <= to + 1e-9; t += 0.02) {
    if (ok(t)) g_data_until = t;
    s.update(t, g_data_until);
  }
}

TEST(CueSchedule, WaitsForTheStreamsThenLabelsEachCueExactly) {
  g_data_until = -1e300;
  CueSchedule s(two_grasps());
  run(s, 0.0, 1.0, [](double) { return false; });
  EXPECT_TRUE(s.paused());
  EXPECT_EQ(s.cue(1.0).state, S::paused);
  EXPECT_NE(s.cue(1.0, "emg silent").message.find("waiting for the devices: emg silent"), std::string::npos);
  EXPECT_TRUE(s.take_labels().empty());
  EXPECT_TRUE(s.gaps().empty()) << "waiting before the start is no gap";

  const double t0 = 1.02;
  run(s, t0, t0 + 2.5, [](double) { return true; });
  const ConsoleCue c = s.cue(t0 + 2.5);
  EXPECT_EQ(c.state, S::hold);
  EXPECT_EQ(c.gesture, "CG");
  EXPECT_EQ(c.next, "SG");
  EXPECT_EQ(c.index, 1);
  EXPECT_EQ(c.total, 4);
  EXPECT_NEAR(c.remaining_s, 0.5, 1e-9);
  run(s, t0 + 2.52, t0 + 20, [](double) { return true; });
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.cue(t0 + 20).state, S::done);
  const auto labels = s.labels();
  ASSERT_EQ(labels.size(), 9u);
  double at = t0;
  const int classes[] = {0, 1, 0, 2, 0, 1, 0, 2, 0};
  const double lengths[] = {2, 1, 0.5, 1, 0.5, 1, 0.5, 1, 0.5};
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EXPECT_DOUBLE_EQ(labels[i].t_start, at) << i;
    EXPECT_NEAR(labels[i].t_end - labels[i].t_start, lengths[i], 1e-12) << i;
    EXPECT_EQ(labels[i].label, classes[i]) << i;
    at = labels[i].t_end;
  }
  EXPECT_EQ(s.take_labels().size(), 9u);
  EXPECT_TRUE(s.take_labels().empty());
}

TEST(CueSchedule, AStreamThatDropsOutPausesAndTheCueStartsOver) {
  g_data_until = -1e300;
  CueSchedule s(two_grasps(), 0.5);
  // Lead-in 0-2, CG 2-3: the data stop after 2.5 (mid-hold) and are back at 4.0.
  run(s, 0.0, 10.0, [](double t) { return t < 2.5 || t >= 4.0; });
  ASSERT_EQ(s.gaps().size(), 1u);
  EXPECT_NEAR(s.gaps()[0].t_start, 2.48, 1e-9) << "where the data stopped, not where the silence was noticed";
  EXPECT_NEAR(s.gaps()[0].t_end, 4.0, 1e-9);
  EXPECT_EQ(s.gaps()[0].cue, "CG");
  const auto labels = s.labels();
  ASSERT_GE(labels.size(), 2u);
  EXPECT_NEAR(labels[0].t_end, 2.0, 1e-9);
  // Nothing of the gap, nor of the abandoned part of the hold, is labelled:
  // the hold starts over when the stream is back.
  EXPECT_EQ(labels[1].label, 1);
  EXPECT_NEAR(labels[1].t_start, 4.0, 1e-9);
  EXPECT_NEAR(labels[1].t_end, 5.0, 1e-9);
  for (const auto& l : labels) EXPECT_TRUE(l.t_end <= 2.5 || l.t_start >= 4.0) << l.t_start << "-" << l.t_end;
  EXPECT_FALSE(s.done());
  run(s, 10.02, 20, [](double) { return true; });
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.labels().size(), 9u) << "every cue completed once";
}

TEST(CueSchedule, ACueIsCompleteOnlyOnceTheDataCoverItsEnd) {
  g_data_until = -1e300;
  CueSchedule s(two_grasps(), 0.5);
  // The data stop at 2.9, inside the first hold (2-3); the silence is
  // noticed at 3.4, after the hold's end: the hold is still abandoned.
  run(s, 0.0, 3.6, [](double t) { return t < 2.9; });
  ASSERT_EQ(s.labels().size(), 1u) << "the lead-in only";
  EXPECT_TRUE(s.paused());
  EXPECT_EQ(s.cue(3.6).gesture, "CG") << "the abandoned hold is the next cue";
}

}  // namespace
}  // namespace midhmi::online
