// Electrode DC offsets, as a new user meets them on a monopolar HD-sEMG
// amplifier: a simulated 64-channel session at 1 kHz with an offset of
// -50 to -65 mV per channel. With the filters started in the steady state
// of the first sample and their settling left out, the normalisation range
// is that of the same session without offsets; started from rest, the
// band-pass would ring at the offset's amplitude and set the range.
#include <gtest/gtest.h>

#include <cmath>

#include "midhmi/core/statistics.hpp"
#include "midhmi/sim/session_simulator.hpp"
#include "midhmi/train/dataset.hpp"

namespace midhmi::train {
namespace {

sim::SimulationOptions one_kilohertz(double offset_min_uv, double offset_max_uv) {
  sim::SimulationOptions o;
  o.device.emg_rate_hz = 1000.0;
  o.plan.grasp_s = 2.0;
  o.plan.rest_s = 1.0;
  o.seed = 21;
  o.emg_dc_offset_min_uv = offset_min_uv;
  o.emg_dc_offset_max_uv = offset_max_uv;
  return o;
}

TEST(DcOffsets, TheNormalisationRangeIsTheSignalsNotTheOffsetsRing) {
  const sim::Subject subject = sim::study_subject(21, 1);
  const io::Recording clean = sim::simulate_session(one_kilohertz(0, 0), subject, 1);
  const io::Recording offset = sim::simulate_session(one_kilohertz(-65000.0, -50000.0), subject, 1);
  // The simulator draws the offsets from a stream of their own: the rest is the same session.
  const Eigen::VectorXf dc = (offset.emg->data - clean.emg->data).colwise().mean().transpose();
  EXPECT_LT(dc.maxCoeff(), -50000.f + 1.f);
  EXPECT_GT(dc.minCoeff(), -65000.f - 1.f);
  EXPECT_GT(dc.maxCoeff() - dc.minCoeff(), 5000.f);  // every channel its own offset

  DatasetOptions o;
  o.align.need_wrist = false;
  o.align.preprocessing = signal::Preprocessing::standard(1000.0);
  const Dataset with = build_dataset({&offset}, {}, {}, {"offset.h5"}, o);
  const Dataset without = build_dataset({&clean}, {}, {}, {"clean.h5"}, o);
  for (Eigen::Index c = 0; c < 64; ++c) {
    const double span = without.range.max[c] - without.range.min[c];
    EXPECT_NEAR(with.range.min[c], without.range.min[c], 0.02 * span) << "channel " << c;
    EXPECT_NEAR(with.range.max[c], without.range.max[c], 0.02 * span) << "channel " << c;
    EXPECT_LT(span, 2000.0);  // microvolts of sEMG, not tens of millivolts of ring
  }

  // Started from rest instead, the first seconds ring at the offset's amplitude.
  auto from_rest = o.align.preprocessing.make_filter(64);
  double ring = 0;
  Eigen::VectorXd x(64);
  for (Eigen::Index k = 0; k < 2000; ++k) {
    x = offset.emg->data.row(k).cast<double>().transpose();
    from_rest.process(x);
    ring = std::max(ring, x.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(ring, 10000.0);
}

}  // namespace
}  // namespace midhmi::train
