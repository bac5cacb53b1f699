#include "midhmi/eval/force_evaluation.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "midhmi/core/error.hpp"
#include "midhmi/core/natural_order.hpp"
#include "midhmi/core/statistics.hpp"
#include "midhmi/io/csv.hpp"
#include "midhmi/io/csv_import.hpp"
#include "midhmi/signal/classifiers/ridge_regression.hpp"
#include "midhmi/signal/metrics.hpp"
#include "midhmi/train/baselines.hpp"

namespace midhmi::eval {
namespace {

using Interval = std::pair<double, double>;

const std::vector<std::string> kNames = {"rest", "grasp"};

// The recording labelled "grasp" over the given intervals and unlabelled
// elsewhere: the force network reads its gesture's windows only.
io::Recording labelled(const GripRecording& g, const std::vector<Interval>& grasp) {
  io::Recording r = g.recording;
  io::LabelStream l;
  l.names = kNames;
  for (const auto& [start, end] : grasp) {
    if (!(end > start)) continue;
    l.t_start.push_back(start);
    l.t_end.push_back(end);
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

// A recording from its first sample to one sample past its last.
Interval whole(const GripRecording& g) {
  const io::EmgStream& e = *g.recording.emg;
  return {e.t.front(), e.t.back() + 1.0 / e.rate_hz};
}

// Ridge's features: the comma-separated groups, in order.
signal::FeatureExtractor ridge_features(const std::string& groups) {
  std::vector<signal::Feature> f;
  std::size_t at = 0;
  while (at <= groups.size()) {
    const std::size_t comma = std::min(groups.find(',', at), groups.size());
    const auto g = signal::feature_group(groups.substr(at, comma - at));
    f.insert(f.end(), g.begin(), g.end());
    at = comma + 1;
  }
  return signal::FeatureExtractor(f, signal::FeatureThresholds(1.0, 1.0));
}

}  // namespace

std::string_view protocol_name(ForceProtocol p) noexcept {
  switch (p) {
    case ForceProtocol::squeeze: return "squeeze";
    case ForceProtocol::with_rest: return "with-rest";
    case ForceProtocol::across: return "across";
  }
  return "?";
}

ForceProtocol protocol_from_name(std::string_view name) {
  for (const auto p : {ForceProtocol::squeeze, ForceProtocol::with_rest, ForceProtocol::across})
    if (protocol_name(p) == name) return p;
  throw ConfigError("unknown force protocol '" + std::string(name) + "' (known: squeeze, with-rest, across)");
}

std::vector<ForceFoldPlan> plan_force_folds(const std::vector<GripRecording>& recordings, ForceProtocol p, double guard_s) {
  std::vector<ForceFoldPlan> out;
  if (p == ForceProtocol::across) {
    std::vector<std::string> people;
    for (const auto& g : recordings)
      if (std::find(people.begin(), people.end(), person_of(g.name)) == people.end()) people.push_back(person_of(g.name));
    for (const auto& person : people) {
      std::vector<const GripRecording*> mine;
      for (const auto& g : recordings)
        if (person_of(g.name) == person) mine.push_back(&g);
      if (mine.size() < 2) continue;
      for (std::size_t k = 0; k < mine.size(); ++k) {
        ForceFoldPlan f;
        for (std::size_t i = 0; i < mine.size(); ++i) {
          if (i == k) continue;
          if (mine[i]->unit != mine[k]->unit)
            throw InputError(mine[i]->name + " gives force in " + mine[i]->unit + ", " + mine[k]->name + " in " + mine[k]->unit +
                             ": one person's recordings must share a unit to train on one and test on the other");
          f.train.push_back({mine[i], {whole(*mine[i])}});
        }
        f.test = mine[k];
        f.tested = whole(*mine[k]);
        f.seed = k;
        out.push_back(std::move(f));
      }
    }
    return out;
  }
  for (const auto& g : recordings) {
    const auto& sq = g.squeezes;
    const int n = int(sq.size());
    const Interval all = whole(g);
    for (int k = 0; k < n; ++k) {
      ForceFoldPlan f;
      f.test = &g;
      f.squeeze = k + 1;
      f.seed = std::uint64_t(k);
      if (p == ForceProtocol::squeeze) {
        std::vector<Interval> others;
        for (int i = 0; i < n; ++i)
          if (i != k) others.push_back(sq[std::size_t(i)]);
        f.train.push_back({&g, others});
        f.tested = sq[std::size_t(k)];
      } else {
        // From the midpoint after the previous squeeze to the midpoint before the
        // next; the training keeps half a window away on both sides, so that no
        // training window reads a tested sample (windows are labelled at their centre).
        const double a = k == 0 ? all.first : 0.5 * (sq[std::size_t(k - 1)].second + sq[std::size_t(k)].first);
        const double b = k == n - 1 ? all.second : 0.5 * (sq[std::size_t(k)].second + sq[std::size_t(k + 1)].first);
        f.train.push_back({&g, {{all.first, a - guard_s}, {b + guard_s, all.second}}});
        f.tested = {a, b};
      }
      out.push_back(std::move(f));
    }
  }
  return out;
}

std::string person_of(const std::string& recording_name) {
  std::string s = std::filesystem::path(recording_name).stem().string();
  if (s.rfind("recording_", 0) == 0) s = s.substr(10);
  const std::size_t u = s.rfind('_');
  if (u != std::string::npos && u + 1 < s.size() &&
      std::all_of(s.begin() + std::ptrdiff_t(u + 1), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    s = s.substr(0, u);
  return s;
}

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
  const signal::FeatureExtractor fx = ridge_features(s.features);
  const double guard_s = 0.5 * s.config.timing.length_s;
  for (const ForceFoldPlan& plan : plan_force_folds(recordings, s.protocol, guard_s)) {
    const GripRecording& g = *plan.test;
    train::TrainData data;
    for (const auto& [r, intervals] : plan.train) {
      data.train.recordings.push_back(labelled(*r, intervals));
      data.train.sources.push_back(r->name);
    }
    data.test.recordings = {labelled(g, {plan.tested})};
    data.test.sources = {g.name + (plan.squeeze ? " squeeze " + std::to_string(plan.squeeze) : std::string())};
    train::TrainConfig c = s.config;
    c.fusion = models::AdfFusion::emg_only;
    c.force_fusion = models::McfFusion::emg_only;
    c.validation_tail = 0;  // every training window trains; selection on them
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
    Rng seeds(mix_seed(c.seed, plan.seed));
    train::McfNetTrain<float> net(mc, seeds.next());
    train::train_mcf(net, d, 1, c.mcf, pool, seeds.next());

    // The tested stretch as one sequence, from a zero state.
    const auto test = train::all_windows(d.test);
    if (test.size() < 2) continue;
    std::vector<double> est, tgt;
    train::predict_mcf(net, {test}, d.samples, est, tgt);

    // Ridge on the same windows: the training windows (all labelled grasp).
    std::vector<train::WindowRef> fit;
    for (const auto& w : train::all_windows(d.train))
      if (w.session->windows[w.window].gesture == 1) fit.push_back(w);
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
      if (s.log_features) x = x.array().log1p().matrix();
    };
    Eigen::MatrixXd xtr, xte;
    Eigen::VectorXd ytr, yte;
    rows(fit, xtr, ytr);
    rows(test, xte, yte);
    signal::RidgeRegression ridge(s.ridge_alpha);
    ridge.fit(xtr, ytr);
    const Eigen::VectorXd p = ridge.predict_rows(xte);
    const std::vector<double> ridge_est(p.data(), p.data() + p.size());

    ForceFold f;
    f.recording = g.name;
    f.unit = g.unit;
    f.squeeze = plan.squeeze;
    f.windows = tgt.size();
    f.r2_net = r2_of(tgt, est);
    f.rmse_net = rmse_of(tgt, est);
    f.r2_ridge = r2_of(tgt, ridge_est);
    f.rmse_ridge = rmse_of(tgt, ridge_est);
    if (progress) progress(f);
    out.push_back(f);
  }
  return out;
}

ForceSummary summarise_force(ForceProtocol protocol, std::vector<ForceFold> folds) {
  if (folds.empty())
    throw InputError("no fold to score by protocol " + std::string(protocol_name(protocol)) +
                     (protocol == ForceProtocol::across ? " (no person with two recordings)" : ""));
  ForceSummary out;
  out.protocol = protocol;
  out.folds = folds.size();
  std::vector<std::string> order;
  std::map<std::string, std::vector<const ForceFold*>> by;
  std::vector<double> net, ridge;
  for (const auto& f : folds) {
    if (!by.count(f.recording)) order.push_back(f.recording);
    by[f.recording].push_back(&f);
    net.push_back(f.r2_net);
    ridge.push_back(f.r2_ridge);
    out.net_above_ridge += f.r2_net > f.r2_ridge;
  }
  for (const auto& name : order) {
    std::vector<double> rn, rr, en, er;
    for (const auto* f : by[name]) {
      rn.push_back(f->r2_net);
      rr.push_back(f->r2_ridge);
      en.push_back(f->rmse_net);
      er.push_back(f->rmse_ridge);
    }
    out.recordings.push_back({name, by[name].front()->unit, rn.size(), median(rn), median(rr), median(en), median(er)});
  }
  out.r2_net = median(net);
  out.r2_ridge = median(ridge);
  out.per_fold = std::move(folds);
  return out;
}

std::string ForceSummary::markdown() const {
  std::string md = "Protocol " + std::string(protocol_name(protocol)) +
                   ".\n\n| recording | folds | R2 MCF-Net (median) | R2 ridge (median) | RMSE MCF-Net (median) | RMSE ridge (median) | unit |\n"
                   "|---|---:|---:|---:|---:|---:|---|\n";
  char buf[512];
  for (const auto& r : recordings) {
    std::snprintf(buf, sizeof buf, "| %s | %zu | %.3f | %.3f | %.2f | %.2f | %s |\n", r.recording.c_str(), r.folds, r.r2_net, r.r2_ridge,
                  r.rmse_net, r.rmse_ridge, r.unit.c_str());
    md += buf;
  }
  std::snprintf(buf, sizeof buf, "| **all folds** | %zu | **%.3f** | **%.3f** | | | |\n\nMCF-Net's R2 above ridge's in %zu of %zu folds.\n",
                folds, r2_net, r2_ridge, net_above_ridge, folds);
  return md + buf;
}

nlohmann::json ForceSummary::to_json() const {
  nlohmann::json fold_list = nlohmann::json::array();
  for (const auto& f : per_fold)
    fold_list.push_back({{"recording", f.recording}, {"squeeze", f.squeeze}, {"windows", f.windows}, {"unit", f.unit},
                         {"r2", {{"mcf", f.r2_net}, {"ridge", f.r2_ridge}}}, {"rmse", {{"mcf", f.rmse_net}, {"ridge", f.rmse_ridge}}}});
  return {{"protocol", std::string(protocol_name(protocol))},
          {"folds", folds},
          {"median_r2", {{"mcf", r2_net}, {"ridge", r2_ridge}}},
          {"mcf_above_ridge", net_above_ridge},
          {"per_fold", fold_list}};
}

}  // namespace midhmi::eval
