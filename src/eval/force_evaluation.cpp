#include "midhmi/eval/force_evaluation.hpp"

#include <algorithm>

#include "midhmi/core/error.hpp"
#include "midhmi/core/natural_order.hpp"
#include "midhmi/io/csv.hpp"
#include "midhmi/io/csv_import.hpp"
#include "midhmi/signal/classifiers/ridge_regression.hpp"
#include "midhmi/signal/metrics.hpp"
#include "midhmi/train/baselines.hpp"

namespace midhmi::eval {
namespace {

const std::vector<std::string> kNames = {"rest", "grasp"};

// The recording labelled "grasp" over the given squeezes and unlabelled
// elsewhere: the force network reads its gesture's windows only.
io::Recording labelled(const GripRecording& g, const std::vector<int>& grasps) {
  io::Recording r = g.recording;
  io::LabelStream l;
  l.names = kNames;
  for (const int i : grasps) {
    l.t_start.push_back(g.squeezes[std::size_t(i)].first);
    l.t_end.push_back(g.squeezes[std::size_t(i)].second);
    l.gesture.push_back(1);
  }
  r.labels = l;
  return r;
}

double r2_of(const std::vector<double>& y, const std::vector<double>& p) {
  return signal::r2(Eigen::Map<const Eigen::VectorXd>(y.data(), Eigen::Index(y.size())),
                    Eigen::Map<const Eigen::VectorXd>(p.data(), Eigen::Index(p.size())));
}
double rmse_of(const std::vector<double>& y, const std::vector<double>& p) {
  return signal::rmse(Eigen::Map<const Eigen::VectorXd>(y.data(), Eigen::Index(y.size())),
                      Eigen::Map<const Eigen::VectorXd>(p.data(), Eigen::Index(p.size())));
}

}  // namespace

std::vector<std::pair<double, double>> squeezes_of(const io::ForceStream& f, const SqueezeOptions& o) {
  std::vector<std::pair<double, double>> runs;
  if (f.value.empty()) return runs;
  const double top = *std::max_element(f.value.begin(), f.value.end());
  if (!(top > 0)) return runs;
  const double on = o.on_fraction * top;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (f.value[k] <= on) continue;
    const double t = f.t[k], t_next = k + 1 < f.size() ? f.t[k + 1] : t + 1.0 / f.rate_hz;
    if (!runs.empty() && t - runs.back().second <= o.merge_s) runs.back().second = t_next;
    else runs.push_back({t, t_next});
  }
  std::erase_if(runs, [&](const auto& r) { return r.second - r.first < o.min_s; });
  return runs;
}

std::vector<GripRecording> read_grip_force(const std::filesystem::path& folder, const SqueezeOptions& o) {
  if (!std::filesystem::is_directory(folder)) throw InputError(folder.string() + ": not a directory");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(folder))
    if (e.path().extension() == ".csv" && e.path().filename().string().rfind("recording_", 0) == 0) files.push_back(e.path());
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return natural_less(a.filename().string(), b.filename().string()); });
  if (files.empty()) throw InputError(folder.string() + ": no recording_*.csv files");
  std::vector<GripRecording> out;
  for (const auto& path : files) {
    const io::CsvTable head = io::CsvTable::read(path);
    const bool newtons = std::find(head.header().begin(), head.header().end(), "force_n") != head.header().end();
    io::CsvImportOptions c;
    c.rate_hz = 200.0;
    c.time_column = "t";
    c.force_column = newtons ? "force_n" : "force_adc";
    c.subject = path.stem().string();
    c.session = "grip";
    c.device = "Thalmic MYO armband with an FSR 402 grip sensor";
    c.layout = "1x8";
    GripRecording g;
    g.name = path.filename().string();
    g.recording = io::import_csv({path}, c);
    g.unit = newtons ? "N" : "ADC";
    g.squeezes = squeezes_of(*g.recording.force, o);
    if (g.squeezes.size() < 2) throw InputError(path.string() + ": fewer than two squeezes to leave one out");
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<ForceFold> run_force_evaluation(const std::vector<GripRecording>& recordings, const ForceSetup& s,
                                            const std::function<void(const ForceFold&)>& progress) {
  std::vector<ForceFold> out;
  ThreadPool pool(std::max(1, s.config.threads));
  const signal::FeatureExtractor fx(s.features, signal::FeatureThresholds(1.0, 1.0));
  for (const auto& g : recordings) {
    for (int k = 0; k < int(g.squeezes.size()); ++k) {
      std::vector<int> others;
      for (int i = 0; i < int(g.squeezes.size()); ++i)
        if (i != k) others.push_back(i);
      train::TrainData data;
      data.train.recordings = {labelled(g, others)};
      data.train.sources = {g.name};
      data.test.recordings = {labelled(g, {k})};
      data.test.sources = {g.name + " squeeze " + std::to_string(k + 1)};
      train::TrainConfig c = s.config;
      c.fusion = models::AdfFusion::emg_only;
      c.force_fusion = models::McfFusion::emg_only;
      c.validation_tail = 0;  // every window of the other squeezes trains; selection on them
      const train::Dataset d = train::build_training_dataset(data, c, true);

      models::McfConfig mc;
      mc.gesture = "grasp";
      mc.emg_channels = d.channels;
      mc.kernel = c.kernel;
      mc.fe_blocks = c.fe_blocks;
      mc.attention = c.attention;
      mc.temporal_kernel = c.temporal_kernel;
      mc.lstm_hidden = c.lstm_hidden;
      mc.fusion = models::McfFusion::emg_only;
      Rng seeds(mix_seed(c.seed, std::uint64_t(k)));
      train::McfNetTrain<float> net(mc, seeds.next());
      train::train_mcf(net, d, 1, c.mcf, pool, seeds.next());

      // The left-out squeeze as one sequence, from a zero state.
      const auto test = train::all_windows(d.test);
      if (test.size() < 2) continue;
      std::vector<double> est, tgt;
      train::predict_mcf(net, {test}, d.samples, est, tgt);

      // Ridge on the same windows: the other squeezes' grasp windows.
      std::vector<train::WindowRef> grasp;
      for (const auto& w : train::all_windows(d.train))
        if (w.session->windows[w.window].gesture == 1) grasp.push_back(w);
      auto rows = [&](const std::vector<train::WindowRef>& ws, Eigen::MatrixXd& x, Eigen::VectorXd& y) {
        x.resize(Eigen::Index(ws.size()), fx.size(d.channels));
        y.resize(Eigen::Index(ws.size()));
        io::Rows<float> session_rows;
        for (std::size_t i = 0; i < ws.size(); ++i) {
          const signal::Window& w = ws[i].session->windows[ws[i].window];
          train::session_rows(*ws[i].session, w.first, std::size_t(d.samples.length), session_rows);
          const auto block = session_rows.leftCols(d.channels).transpose();
          x.row(Eigen::Index(i)) = fx.extract(block.cast<double>()).transpose();
          y[Eigen::Index(i)] = w.force;
        }
      };
      Eigen::MatrixXd xtr, xte;
      Eigen::VectorXd ytr, yte;
      rows(grasp, xtr, ytr);
      rows(test, xte, yte);
      signal::RidgeRegression ridge(s.ridge_alpha);
      ridge.fit(xtr, ytr);
      const Eigen::VectorXd p = ridge.predict_rows(xte);
      const std::vector<double> ridge_est(p.data(), p.data() + p.size());

      ForceFold f;
      f.recording = g.name;
      f.unit = g.unit;
      f.squeeze = k + 1;
      f.windows = tgt.size();
      f.r2_net = r2_of(tgt, est);
      f.rmse_net = rmse_of(tgt, est);
      f.r2_ridge = r2_of(tgt, ridge_est);
      f.rmse_ridge = rmse_of(tgt, ridge_est);
      if (progress) progress(f);
      out.push_back(f);
    }
  }
  return out;
}

}  // namespace midhmi::eval
