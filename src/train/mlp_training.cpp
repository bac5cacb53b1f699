// Training the stationarity MLP: its samples from recordings and trials, the epochs, accuracy.
#include "midhmi/train/trainer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "midhmi/core/error.hpp"
#include "midhmi/core/random.hpp"
#include "midhmi/signal/metrics.hpp"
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

// The contract's input at sample k: [a(k), w(k), a(k-1), w(k-1), ..., a(k-5), w(k-5)].
void contract_input(const io::Rows<double>& acc, const io::Rows<double>& gyro, Eigen::Index k, Eigen::Ref<Eigen::VectorXd> x) {
  for (int j = 0; j < 6; ++j) {
    x.segment<3>(6 * j) = acc.row(k - j).transpose();
    x.segment<3>(6 * j + 3) = gyro.row(k - j).transpose();
  }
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
  out.x.resize(36, Eigen::Index(n - 5));
  for (std::size_t k = 5; k < n; ++k) {
    contract_input(imu.acc, imu.gyro, Eigen::Index(k), out.x.col(Eigen::Index(k - 5)));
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
  out.x.resize(36, Eigen::Index(n > 5 ? n - 5 : 0));
  for (std::size_t k = 5; k < n; ++k) {
    contract_input(acc, gyro, Eigen::Index(k), out.x.col(Eigen::Index(k - 5)));
    out.y.push_back(trial.samples[k].stationary_label == 1 ? 1 : 0);
  }
  return out;
}

double mlp_accuracy(StationarityMlpTrain<float>& net, const StationaritySamples& s) {
  if (s.y.empty()) return 0;
  long right = 0;
  constexpr Eigen::Index kBatch = 1024;
  for (Eigen::Index b = 0; b < s.x.cols(); b += kBatch) {
    const Eigen::Index e = std::min(s.x.cols(), b + kBatch);
    const auto logits = net.forward(s.x.middleCols(b, e - b).cast<float>());
    for (Eigen::Index i = 0; i < logits.cols(); ++i) right += argmax(logits, i) == s.y[std::size_t(b + i)];
  }
  return double(right) / double(s.y.size());
}

NetworkReport train_mlp(StationarityMlpTrain<float>& net, const StationaritySamples& train,
                        const StationaritySamples* validation, const MlpTrainOptions& o, ThreadPool& pool,
                        std::uint64_t seed, const Progress& progress) {
  const auto t_start = Clock::now();
  if (train.y.empty()) throw InputError("zupt: no samples to train the stationarity MLP on");
  net.set_thread_pool(pool);
  const Eigen::VectorXd mean = train.x.rowwise().mean();
  const Eigen::VectorXd sd =
      ((train.x.colwise() - mean).array().square().rowwise().sum() / double(train.x.cols())).sqrt().max(1e-6).matrix();
  net.set_standardisation(mean.cast<float>(), sd.cast<float>());
  const StateDict<float> state = net.state_dict();
  Optimiser opt(state, o.optimiser);
  Rng rng(seed);
  std::vector<Eigen::Index> order(std::size_t(train.x.cols()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = Eigen::Index(i);
  const StationaritySamples& val = validation ? *validation : train;
  NetworkReport rep;
  rep.train_items = long(train.y.size());
  rep.val_items = long(val.y.size());
  nn::Mat<float> x;
  std::vector<int> targets;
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
        x.col(Eigen::Index(i - b)) = train.x.col(order[i]).cast<float>();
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
