#pragma once
// The training layers (nn/train/, docs/training-internals.md) under the
// names the networks in training form are written in. The order of the
// modules is nn < nn training layers < models < train: the layers know
// nothing of the networks' configs, the networks here build on both.
#include "midhmi/core/random.hpp"
#include "midhmi/core/thread_pool.hpp"
#include "midhmi/nn/param.hpp"
#include "midhmi/nn/tensor.hpp"
#include "midhmi/nn/train/batch.hpp"
#include "midhmi/nn/train/parameters.hpp"

namespace midhmi::train {

using nn::In;
using nn::join;
using nn::Mat;
using nn::Out;
using nn::ParamSource;
using nn::ParamSpecs;
using nn::Vec;
using nn::VecIn;
using nn::train::BatchLayout;
using nn::train::Buffer;
using nn::train::Counter;
using nn::train::Index;
using nn::train::Param;
using nn::train::Shape;
using nn::train::StateDict;
using nn::train::StateSource;
using nn::train::check_batch;
using nn::train::window;
using nn::train::zero_padding;

}  // namespace midhmi::train
