// Classical sEMG features (signal/features.hpp) over windows of NumPy
// arrays, with LibEMG's names and layout: windows [n, C, T] (LibEMG's
// [windows, channels, samples]), or one window [C, T].
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "midhmi/signal/features.hpp"

namespace midhmi::python {
namespace {

template <class T>
using Window = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

std::vector<signal::Feature> features_of(py::handle spec) {
  if (py::isinstance<py::str>(spec)) return signal::feature_group(spec.cast<std::string>());
  std::vector<signal::Feature> out;
  for (py::handle name : spec) out.push_back(signal::feature_from_name(py::str(name).cast<std::string>()));
  return out;
}

// ZC's and SSC's thresholds have no default (features.hpp): required when
// used. Each is None or a number.
signal::FeatureThresholds thresholds_for(const std::vector<signal::Feature>& features, py::handle zc_obj, py::handle ssc_obj,
                                         const std::string& who) {
  const double zc = zc_obj.is_none() ? 0.0 : zc_obj.cast<double>(), ssc = ssc_obj.is_none() ? 0.0 : ssc_obj.cast<double>();
  for (const signal::Feature f : features) {
    if (f == signal::Feature::zc && zc_obj.is_none())
      throw ConfigError(who + ": ZC needs zc_threshold (signal units, uV for midhmi sEMG; no default: choose it from the noise)");
    if (f == signal::Feature::ssc && ssc_obj.is_none())
      throw ConfigError(who + ": SSC needs ssc_threshold (squared signal units, uV^2; no default: choose it from the noise)");
  }
  return signal::FeatureThresholds(zc, ssc);
}

// The windows argument, float32 or float64, [C, T] or [n, C, T].
struct Windows {
  py::array array;
  bool single = false;
  py::ssize_t n = 0, channels = 0, samples = 0;
};

Windows windows_arg(py::handle obj, const std::string& name) {
  Windows w;
  py::array a = py::array::ensure(obj);
  if (!a) throw InputError(name + ": expected a NumPy array");
  if (py::isinstance<py::array_t<float>>(a)) w.array = Array<float>::ensure(a);
  else if (py::isinstance<py::array_t<double>>(a)) w.array = Array<double>::ensure(a);
  else throw InputError(name + " has dtype " + dtype_name(a) + ", expected float32 or float64");
  if (w.array.ndim() == 2) {
    w.single = true;
    w.n = 1, w.channels = w.array.shape(0), w.samples = w.array.shape(1);
  } else if (w.array.ndim() == 3) {
    w.n = w.array.shape(0), w.channels = w.array.shape(1), w.samples = w.array.shape(2);
  } else {
    check_shape(w.array, name, {{-1, "n"}, {-1, "C"}, {-1, "T"}});
  }
  if (py::isinstance<py::array_t<float>>(w.array)) require_finite(py::array_t<float, py::array::c_style>(w.array), name);
  else require_finite(py::array_t<double, py::array::c_style>(w.array), name);
  return w;
}

// f(window k as an Eigen map, out row) for every window, without the GIL.
template <class F>
void for_each_window(const Windows& w, F&& f) {
  py::gil_scoped_release unlocked;
  const py::ssize_t step = w.channels * w.samples;
  if (py::isinstance<py::array_t<float>>(w.array)) {
    const float* p = static_cast<const float*>(w.array.data());
    for (py::ssize_t k = 0; k < w.n; ++k) f(k, Window<float>(p + k * step, w.channels, w.samples));
  } else {
    const double* p = static_cast<const double*>(w.array.data());
    for (py::ssize_t k = 0; k < w.n; ++k) f(k, Window<double>(p + k * step, w.channels, w.samples));
  }
}

struct PyFeatureExtractor {
  signal::FeatureExtractor extractor;
  std::string who = "FeatureExtractor";  // for messages

  // The feature vectors, one row per window (n x d, row-major), and the windows' shape.
  std::vector<double> rows(py::handle windows, Windows& w) const {
    w = windows_arg(windows, who + ": windows");
    const py::ssize_t d = extractor.size(w.channels);
    std::vector<double> out(std::size_t(w.n * d));
    for_each_window(w, [&](py::ssize_t k, const auto& win) {
      const Eigen::VectorXd v = extractor.extract(win);
      std::copy(v.data(), v.data() + d, out.data() + k * d);
    });
    return out;
  }

  py::array_t<double> extract(py::handle windows) const {
    Windows w;
    const std::vector<double> v = rows(windows, w);
    const py::ssize_t d = extractor.size(w.channels);
    py::array_t<double> out = w.single ? py::array_t<double>(d) : py::array_t<double>({w.n, d});
    std::copy(v.begin(), v.end(), out.mutable_data());
    return out;
  }

  py::dict extract_features(py::handle windows) const {
    Windows w;
    const std::vector<double> v = rows(windows, w);
    const py::ssize_t c = w.channels, d = extractor.size(c);
    py::dict out;
    for (std::size_t k = 0; k < extractor.features().size(); ++k) {
      py::array_t<double> a = w.single ? py::array_t<double>(c) : py::array_t<double>({w.n, c});
      double* p = a.mutable_data();
      for (py::ssize_t i = 0; i < w.n; ++i)
        for (py::ssize_t j = 0; j < c; ++j) *p++ = v[std::size_t(i * d + py::ssize_t(k) * c + j)];
      out[py::str(std::string(signal::feature_name(extractor.features()[k])))] = a;
    }
    return out;
  }
};

}  // namespace

void bind_features(py::module_& m) {
  std::vector<std::string> names;
  for (auto f : {signal::Feature::mav, signal::Feature::rms, signal::Feature::wl, signal::Feature::zc, signal::Feature::ssc, signal::Feature::var})
    names.emplace_back(signal::feature_name(f));
  m.attr("FEATURES") = py::tuple(py::cast(names));
  m.def(
      "feature_group",
      [](const std::string& name) {
        std::vector<std::string> out;
        for (auto f : signal::feature_group(name)) out.emplace_back(signal::feature_name(f));
        return out;
      },
      py::arg("name"), "The features of a group: 'HTD' (Hudgins' set: MAV, ZC, SSC, WL) or a single feature's name.");

  py::class_<PyFeatureExtractor>(m, "FeatureExtractor",
                                 "Feature vectors of sEMG windows (docs/baselines.md), feature-major: every channel of the first\n"
                                 "feature, then of the next ('MAV_ch0' .. 'MAV_ch{C-1}', 'ZC_ch0', ...).\n\n"
                                 "  features: a group name ('HTD') or a list of names from FEATURES\n"
                                 "  zc_threshold (signal units), ssc_threshold (squared units): required when ZC / SSC are used")
      .def(py::init([](py::handle features, py::handle zc, py::handle ssc) {
             const auto f = features_of(features);
             return PyFeatureExtractor{signal::FeatureExtractor(f, thresholds_for(f, zc, ssc, "FeatureExtractor"))};
           }),
           py::arg("features") = "HTD", py::kw_only(), py::arg("zc_threshold") = py::none(), py::arg("ssc_threshold") = py::none())
      .def_property_readonly("features",
                             [](const PyFeatureExtractor& e) {
                               std::vector<std::string> out;
                               for (auto f : e.extractor.features()) out.emplace_back(signal::feature_name(f));
                               return out;
                             })
      .def("names", [](const PyFeatureExtractor& e, int channels) { return e.extractor.names(channels); }, py::arg("channels"),
           "The name of every entry of the feature vector: 'MAV_ch0', ...")
      .def("size", [](const PyFeatureExtractor& e, int channels) { return e.extractor.size(channels); }, py::arg("channels"))
      .def("extract", &PyFeatureExtractor::extract, py::arg("windows"),
           "windows float32/float64 [n, C, T] -> float64 [n, len(features) * C]; one window [C, T] -> [len(features) * C].")
      .def("extract_features", &PyFeatureExtractor::extract_features, py::arg("windows"),
           "LibEMG's layout: {name: float64 [n, C]} for windows [n, C, T] ([C] for one window [C, T]).");

  m.def(
      "feature",
      [](const std::string& name, py::handle windows, py::handle threshold) {
        const signal::Feature f = signal::feature_from_name(name);
        const bool takes = f == signal::Feature::zc || f == signal::Feature::ssc;
        if (!threshold.is_none() && !takes) throw ConfigError("feature: " + name + " takes no threshold");
        const py::object none = py::none();
        PyFeatureExtractor e{signal::FeatureExtractor(std::vector<signal::Feature>{f},
                                                      thresholds_for({f}, f == signal::Feature::zc ? threshold : py::handle(none),
                                                                     f == signal::Feature::ssc ? threshold : py::handle(none), "feature")),
                             "feature"};
        return e.extract(windows);
      },
      py::arg("name"), py::arg("windows"), py::arg("threshold") = py::none(),
      "One feature ('MAV', 'RMS', 'WL', 'ZC', 'SSC', 'VAR') per channel: windows [n, C, T] -> [n, C]; [C, T] -> [C].\n"
      "ZC and SSC need their threshold (signal units, and squared units for SSC).");
}

}  // namespace midhmi::python
