#pragma once
// An armband worn turned: the same muscles under other electrodes. A
// network's sEMG channels can be re-indexed exactly: every tensor axis
// that runs over the sEMG channels (the normalisation buffers, the feature
// extractors' convolutions and BatchNorms, whose residual sums keep channel
// i channel i, the channel attention's encoder inputs and decoder outputs,
// fc1's inputs; MCF-Net's fusion convolutions and the LSTM's inputs) is
// permuted alike, and the network then computes on the new channel order
// what it computed on the old one. Adapting a parent to a new user picks the
// ring rotation under which the parent already recognises the user's
// training windows best (train_model, InitOptions::align_electrodes).
#include <string>
#include <vector>

#include "midhmi/train/augmentation.hpp"
#include "midhmi/train/layers.hpp"

namespace midhmi::train {

/// perm[i]: the channel of the old order that channel i of the new order
/// plays, for a layout turned by `steps` electrodes around each ring
/// (channel i = ring r, column j plays ring r, column (j + steps) mod columns).
std::vector<int> ring_rotation(const RingLayout& rings, int steps);

/// Re-indexes the sEMG channels of a network's state (ADF-Net under
/// `adf`, an MCF-Net under `mcf.<gesture>`): afterwards, on input u, it
/// computes what it computed before on x with x[perm[i]] = u[i].
/// `emg_channels` is Cs; the quaternion channels (Cs .. Cs + 3 of the fused
/// branches) keep their places. ConfigError for a permutation of another size.
void permute_emg_channels(const StateDict<float>& state, const std::string& prefix, int emg_channels, const std::vector<int>& perm);

}  // namespace midhmi::train
