// Training the stationarity MLP: its samples from recordings and trials, the epochs, accuracy.
#include "midhmi/train/trainer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "midhmi/core/error.hpp"
#include "midhmi/core/random.hpp"
#include "midhmi/signal/metrics.hpp"
#include "midhmi/train/column_stream_sum.hpp"
#include "midhmi/train/losses.hpp"

#include "epoch_loop.hpp"

namespace midhmi::train {

using loop::argmax;
using loop::EpochScores;
using loop::Clock;
using loop::Optimiser;
using loop::run_epochs;
using loop::seconds_since;
using nn::train::StateDict;

namespace {

// The readings of an IMU as the samples' store: acc then gyro, one column a reading.
Eigen::MatrixXd readings(const io::Rows<double>& acc, const io::Rows<double>& gyro) {
  Eigen::MatrixXd imu(6, acc.rows());
  imu.topRows(3) = acc.transpose();
  imu.bottomRows(3) = gyro.transpose();
  return imu;
}

// z-scoring of the inputs: mean and population deviation over the samples,
// each a column of the 36 x N matrix of their inputs. Summed as Eigen sums
// that matrix's rows (ColumnStreamSum), so that the statistics, and so the
// model file, are those of the matrix held whole.
std::pair<Eigen::VectorXd, Eigen::VectorXd> input_statistics(const StationaritySamples& s) {
  const auto n = Eigen::Index(s.size());
  Eigen::VectorXd x(36);
  ColumnStreamSum sum(36, n);
  SampleInputs in(s, true);
  for (std::size_t i = 0; i < s.size(); ++i) {
    in.input(i, x);
    sum.add(x);
  }
  const Eigen::VectorXd mean = sum.sums() / double(n);
  ColumnStreamSum square(36, n);
  SampleInputs again(s, true);
  for (std::size_t i = 0; i < s.size(); ++i) {
    again.input(i, x);
    square.add((x - mean).array().square().matrix());
  }
  const Eigen::VectorXd sd = (square.sums().array() / double(n)).sqrt().max(1e-6).matrix();
  return {mean, sd};
}

}  // namespace

std::optional<StationaritySamples> stationarity_samples(const io::Recording& r, const MlpTrainOptions& o) {
  if (!r.hand_imu || !r.hand_imu->has_acc() || !r.hand_imu->has_gyro() || r.hand_imu->size() < 7) return std::nullopt;
  const io::ImuStream& imu = *r.hand_imu;
  if (imu.gravity != GravityMode::included) throw InputError(r.subject + "/" + r.session + ": the stationarity MLP reads specific force (stream 'hand_imu' has gravity removed)");
  const std::size_t n = imu.size();
  std::vector<std::uint8_t> still(n, 0);
  StationaritySamples out;
  if (r.mocap && r.mocap->size() > 2) {
    // Speed of the motion-capture position by a central difference over +-speed_span_s.
    out.label_source = "motion-capture speed < " + std::to_string(o.stationary_speed_m_s) + " m/s";
    const auto& mt = r.mocap->t;
    auto position_at = [&](double t, Eigen::Vector3d& p) {
      if (t < mt.front() || t > mt.back()) return false;
      const auto it = std::upper_bound(mt.begin(), mt.end(), t);
      const std::size_t j = std::size_t(std::min<std::ptrdiff_t>(it - mt.begin(), std::ptrdiff_t(mt.size()) - 1)), i = j ? j - 1 : 0;
      const double a = mt[j] > mt[i] ? (t - mt[i]) / (mt[j] - mt[i]) : 0.0;
      p = ((1 - a) * r.mocap->position.row(Eigen::Index(i)) + a * r.mocap->position.row(Eigen::Index(j))).transpose();
      return true;
    };
    for (std::size_t k = 0; k < n; ++k) {
      Eigen::Vector3d a, b;
      if (position_at(imu.t[k] - o.speed_span_s, a) && position_at(imu.t[k] + o.speed_span_s, b))
        still[k] = (b - a).norm() / (2 * o.speed_span_s) < o.stationary_speed_m_s;
    }
  } else if (r.truth && r.truth->series.count("hand_stationary") && r.truth->size() == n) {
    out.label_source = "the recording's ground truth (hand_stationary)";
    const auto& s = r.truth->series.at("hand_stationary");
    for (std::size_t k = 0; k < n; ++k) still[k] = s(Eigen::Index(k), 0) > 0.5;
  } else {
    return std::nullopt;
  }
  out.imu = readings(imu.acc, imu.gyro);
  for (std::size_t k = 5; k < n; ++k) {
    out.newest.push_back(Eigen::Index(k));
    bool all = true;
    for (std::size_t j = 0; j < 6; ++j) all = all && still[k - j];
    out.y.push_back(all ? 1 : 0);
  }
  return out;
}

StationaritySamples stationarity_samples(const io::ImuCsv& trial) {
  if (!trial.has_stationary) throw InputError(trial.source + ": no stationarity column to train on");
  const std::size_t n = trial.samples.size();
  io::Rows<double> acc(Eigen::Index(n), 3), gyro(Eigen::Index(n), 3);
  for (std::size_t k = 0; k < n; ++k) {
    acc.row(Eigen::Index(k)) = trial.samples[k].acc.transpose();
    gyro.row(Eigen::Index(k)) = trial.samples[k].gyro.transpose();
  }
  StationaritySamples out;
  out.label_source = trial.source + " labels";
  out.imu = readings(acc, gyro);
  for (std::size_t k = 5; k < n; ++k) {
    out.newest.push_back(Eigen::Index(k));
    out.y.push_back(trial.samples[k].stationary_label == 1 ? 1 : 0);
  }
  return out;
}

double mlp_accuracy(StationarityMlpTrain<float>& net, const StationaritySamples& s) {
  if (s.y.empty()) return 0;
  long right = 0;
  constexpr std::size_t kBatch = 1024;
  nn::Mat<float> x;
  SampleInputs in(s, true);
  for (std::size_t b = 0; b < s.size(); b += kBatch) {
    const std::size_t e = std::min(s.size(), b + kBatch);
    x.resize(36, Eigen::Index(e - b));
    for (std::size_t i = b; i < e; ++i) in.input(i, x.col(Eigen::Index(i - b)));
    const auto logits = net.forward(x);
    for (Eigen::Index i = 0; i < logits.cols(); ++i) right += argmax(logits, i) == s.y[b + std::size_t(i)];
  }
  return double(right) / double(s.y.size());
}

NetworkReport train_mlp(StationarityMlpTrain<float>& net, const StationaritySamples& train,
                        const StationaritySamples* validation, const MlpTrainOptions& o, ThreadPool& pool,
                        std::uint64_t seed, const Progress& progress) {
  const auto t_start = Clock::now();
  if (train.y.empty()) throw InputError("zupt: no samples to train the stationarity MLP on");
  net.set_thread_pool(pool);
  const auto [mean, sd] = input_statistics(train);
  net.set_standardisation(mean.cast<float>(), sd.cast<float>());
  const StateDict<float> state = net.state_dict();
  Optimiser opt(state, o.optimiser);
  Rng rng(seed);
  std::vector<Eigen::Index> order(train.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = Eigen::Index(i);
  const StationaritySamples& val = validation ? *validation : train;
  NetworkReport rep;
  rep.train_items = long(train.y.size());
  rep.val_items = long(val.y.size());
  nn::Mat<float> x;
  std::vector<int> targets;
  SampleInputs in(train, false);
  run_epochs("zupt", "CA", o.optimiser, opt, state, rep, progress, [&] {
    shuffle(order, rng);
    double loss_sum = 0;
    long right = 0;
    const std::size_t batch = std::size_t(std::max(1, o.optimiser.batch));
    for (std::size_t b = 0; b < order.size(); b += batch) {
      const std::size_t e = std::min(order.size(), b + batch);
      x.resize(36, Eigen::Index(e - b));
      targets.clear();
      for (std::size_t i = b; i < e; ++i) {
        in.input(std::size_t(order[i]), x.col(Eigen::Index(i - b)));
        targets.push_back(train.y[std::size_t(order[i])]);
      }
      net.zero_grad();
      const auto logits = net.forward(x);
      for (Eigen::Index i = 0; i < logits.cols(); ++i) right += argmax(logits, i) == targets[std::size_t(i)];
      const LossAndGradient ce = cross_entropy(logits.cast<double>(), targets);
      loss_sum += ce.loss * double(e - b);
      net.backward(ce.grad.cast<float>());
      opt.step();
    }
    const double val_ca = mlp_accuracy(net, val);
    return EpochScores{loss_sum / double(order.size()), double(right) / double(order.size()), val_ca,
                       double(order.size() + val.y.size())};
  });
  rep.seconds = seconds_since(t_start);
  return rep;
}

}  // namespace midhmi::train
