#pragma once
// The smallest training configuration that still learns the synthetic
// active-channel recordings, shared by the tests that run train_model().
#include "midhmi/train/train_model.hpp"

namespace midhmi::train::synthetic {

/// ADF-Net only (emg_only, kernel 3, one residual block, 16 hidden units),
/// 0.2 s windows every 0.1 s; no force or stationarity networks. Each test
/// sets the epochs and threads it needs.
inline TrainConfig small_adf_config(int epochs, int threads) {
  TrainConfig c;
  c.fusion = models::AdfFusion::emg_only;
  c.kernel = 3;
  c.fe_blocks = 1;
  c.hidden = 16;
  c.timing = {0.2, 0.1};
  c.train_force = c.train_stationarity = false;
  c.adf.optimiser.epochs = epochs;
  c.threads = threads;
  return c;
}

}  // namespace midhmi::train::synthetic
