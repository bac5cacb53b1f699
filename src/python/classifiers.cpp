// The classical classifiers and metrics (signal/classifiers/, signal/metrics.hpp)
// on NumPy feature matrices: X float64 [n, d], labels integers 0..K-1.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "midhmi/signal/classifiers/decision_tree.hpp"
#include "midhmi/signal/classifiers/knn.hpp"
#include "midhmi/signal/classifiers/lda.hpp"
#include "midhmi/signal/classifiers/make_classifier.hpp"
#include "midhmi/signal/classifiers/random_forest.hpp"
#include "midhmi/signal/classifiers/standardised_classifier.hpp"
#include "midhmi/signal/metrics.hpp"

namespace midhmi::python {
namespace {

using signal::Classifier;
using RowsXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::MatrixXd matrix_arg(py::handle obj, const std::string& name) {
  const Array<double> a = as_array<double>(obj, name);
  check_shape(a, name, {{-1, "n"}, {-1, "d"}});
  require_finite(a, name);
  return Eigen::Map<const RowsXd>(a.data(), a.shape(0), a.shape(1));
}

// A copy of an unfitted classifier of one of the four kinds (what
// StandardisedClassifier wraps; its own instance, so that fitting one never
// changes another).
std::unique_ptr<Classifier> clone(const Classifier& c) {
  if (auto p = dynamic_cast<const signal::LdaClassifier*>(&c)) return std::make_unique<signal::LdaClassifier>(p->params());
  if (auto p = dynamic_cast<const signal::KnnClassifier*>(&c)) return std::make_unique<signal::KnnClassifier>(p->params());
  if (auto p = dynamic_cast<const signal::DecisionTree*>(&c)) return std::make_unique<signal::DecisionTree>(p->params());
  if (auto p = dynamic_cast<const signal::RandomForest*>(&c)) return std::make_unique<signal::RandomForest>(p->params());
  throw ConfigError("StandardisedClassifier wraps an LdaClassifier, KnnClassifier, DecisionTree or RandomForest");
}

void fit(Classifier& c, py::handle X_obj, py::handle y_obj, std::optional<int> n_classes) {
  const std::string who = std::string(c.name()) + ".fit: ";
  const Eigen::MatrixXd X = matrix_arg(X_obj, who + "X");
  const std::vector<int> y = int_vector(y_obj, who + "y");
  if (std::ptrdiff_t(y.size()) != X.rows())
    throw InputError(who + "y has " + std::to_string(y.size()) + " labels, X has " + std::to_string(X.rows()) + " rows");
  const int k = n_classes ? *n_classes : (y.empty() ? 0 : *std::max_element(y.begin(), y.end()) + 1);
  py::gil_scoped_release unlocked;
  c.fit(X, y, k);
}

py::object predict(const Classifier& c, py::handle X_obj) {
  const std::string who = std::string(c.name()) + ".predict: X";
  const Array<double> a = as_array<double>(X_obj, who);
  if (a.ndim() == 1) {
    require_finite(a, who);
    return py::int_(c.predict(Eigen::Map<const Eigen::VectorXd>(a.data(), a.size())));
  }
  const Eigen::MatrixXd X = matrix_arg(a, who);
  std::vector<int> p;
  {
    py::gil_scoped_release unlocked;
    p = c.predict_rows(X);
  }
  return vector_array(std::vector<std::int64_t>(p.begin(), p.end()));
}

py::array_t<double> predict_proba(const Classifier& c, py::handle X_obj) {
  const std::string who = std::string(c.name()) + ".predict_proba: X";
  const Array<double> a = as_array<double>(X_obj, who);
  if (a.ndim() == 1) {
    require_finite(a, who);
    return eigen_array(c.predict_proba(Eigen::Map<const Eigen::VectorXd>(a.data(), a.size())));
  }
  const Eigen::MatrixXd X = matrix_arg(a, who);
  RowsXd P(X.rows(), c.n_classes());
  {
    py::gil_scoped_release unlocked;
    for (Eigen::Index i = 0; i < X.rows(); ++i) P.row(i) = c.predict_proba(X.row(i).transpose()).transpose();
  }
  return eigen_array(P);
}

Eigen::VectorXd vector_arg(py::handle obj, const std::string& name) {
  const Array<double> a = as_array<double>(obj, name);
  check_shape(a, name, {{-1, "n"}});
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.size());
}

}  // namespace

void bind_classifiers(py::module_& m) {
  py::class_<Classifier>(m, "Classifier",
                         "midhmi's classical classifiers (docs/baselines.md): fit(X [n, d] float64, y [n] integers 0..K-1,\n"
                         "n_classes=K, default max(y) + 1), then predict / predict_proba one vector [d] or the rows of [n, d].\n"
                         "Ties go to the lower class index.")
      .def("fit", &fit, py::arg("X"), py::arg("y"), py::arg("n_classes") = py::none())
      .def("predict", &predict, py::arg("X"), "The class of a vector [d] (an int) or of every row of [n, d] (int64 [n]).")
      .def("predict_proba", &predict_proba, py::arg("X"), "Class probabilities: [K] for a vector, [n, K] for rows.")
      .def_property_readonly("name", [](const Classifier& c) { return std::string(c.name()); }, "'LDA', 'KNN', 'DT' or 'RF'")
      .def_property_readonly("fitted", &Classifier::fitted)
      .def_property_readonly("n_classes", &Classifier::n_classes)
      .def_property_readonly("n_features", &Classifier::n_features);

  py::class_<signal::LdaClassifier, Classifier>(m, "LdaClassifier", "Linear discriminant analysis with a relative ridge.")
      .def(py::init([](double ridge) { return signal::LdaClassifier({ridge}); }), py::kw_only(),
           py::arg("ridge") = signal::LdaClassifier::Params{}.ridge)
      .def("discriminants", [](const signal::LdaClassifier& c, py::handle x) { return eigen_array(c.discriminants(vector_arg(x, "LDA.discriminants: x"))); })
      .def_property_readonly("coefficients", [](const signal::LdaClassifier& c) { return eigen_array(c.coefficients()); }, "K x d")
      .def_property_readonly("intercepts", [](const signal::LdaClassifier& c) { return eigen_array(c.intercepts()); })
      .def_property_readonly("means", [](const signal::LdaClassifier& c) { return eigen_array(c.means()); })
      .def_property_readonly("priors", [](const signal::LdaClassifier& c) { return eigen_array(c.priors()); })
      .def_property_readonly("covariance", [](const signal::LdaClassifier& c) { return eigen_array(c.covariance()); });

  py::class_<signal::KnnClassifier, Classifier>(m, "KnnClassifier", "k nearest neighbours (Euclidean), ties to lower indices.")
      .def(py::init([](int k) { return signal::KnnClassifier({k}); }), py::kw_only(), py::arg("k") = signal::KnnClassifier::Params{}.k)
      .def("neighbours", [](const signal::KnnClassifier& c, py::handle x) { return c.neighbours(vector_arg(x, "KNN.neighbours: x")); },
           py::arg("x"), "The training rows of the k nearest samples, nearest first.");

  py::class_<signal::DecisionTree, Classifier>(m, "DecisionTree", "A CART tree on Gini impurity.")
      .def(py::init([](std::optional<int> max_depth, int min_samples_leaf, std::optional<int> max_features, std::uint64_t seed) {
             return signal::DecisionTree({max_depth, min_samples_leaf, max_features, seed});
           }),
           py::kw_only(), py::arg("max_depth") = py::none(), py::arg("min_samples_leaf") = 1, py::arg("max_features") = py::none(),
           py::arg("seed") = 0)
      .def_property_readonly("depth", &signal::DecisionTree::depth)
      .def_property_readonly("n_leaves", &signal::DecisionTree::n_leaves);

  py::class_<signal::RandomForest, Classifier>(m, "RandomForest", "Bootstrap CART trees with random feature subsets, soft voting.")
      .def(py::init([](int n_trees, std::optional<int> max_depth, int min_samples_leaf, std::optional<int> max_features, bool bootstrap,
                       std::uint64_t seed) {
             return signal::RandomForest({n_trees, max_depth, min_samples_leaf, max_features, bootstrap, seed});
           }),
           py::kw_only(), py::arg("n_trees") = signal::RandomForest::Params{}.n_trees, py::arg("max_depth") = py::none(),
           py::arg("min_samples_leaf") = 1, py::arg("max_features") = py::none(), py::arg("bootstrap") = true, py::arg("seed") = 0)
      .def_property_readonly("n_trees", [](const signal::RandomForest& c) { return c.trees().size(); });

  py::class_<signal::StandardisedClassifier, Classifier>(
      m, "StandardisedClassifier", "A classifier with z-scoring in front, fitted on the training set alone (a copy of `inner`).")
      .def(py::init([](const Classifier& inner) { return std::make_unique<signal::StandardisedClassifier>(clone(inner)); }), py::arg("inner"))
      .def_property_readonly("mean", [](const signal::StandardisedClassifier& c) { return eigen_array(c.standardiser().mean()); })
      .def_property_readonly("scale", [](const signal::StandardisedClassifier& c) { return eigen_array(c.standardiser().scale()); });

  m.def("make_classifier", &signal::make_classifier, py::arg("name"), "'LDA', 'KNN', 'DT' or 'RF' with the default parameters.");

  m.def(
      "classification_accuracy",
      [](py::handle y_true, py::handle y_pred) {
        return signal::classification_accuracy(int_vector(y_true, "classification_accuracy: y_true"),
                                               int_vector(y_pred, "classification_accuracy: y_pred"));
      },
      py::arg("y_true"), py::arg("y_pred"));
  m.def(
      "confusion_matrix",
      [](py::handle y_true, py::handle y_pred, int n_classes) {
        return eigen_array(signal::confusion_matrix(int_vector(y_true, "confusion_matrix: y_true"), int_vector(y_pred, "confusion_matrix: y_pred"),
                                                    n_classes));
      },
      py::arg("y_true"), py::arg("y_pred"), py::arg("n_classes"), "K x K: rows the true class, columns the predicted one.");
  m.def(
      "macro_f1",
      [](py::handle y_true, py::handle y_pred, int n_classes) {
        return signal::macro_f1(signal::confusion_matrix(int_vector(y_true, "macro_f1: y_true"), int_vector(y_pred, "macro_f1: y_pred"), n_classes));
      },
      py::arg("y_true"), py::arg("y_pred"), py::arg("n_classes"));
  m.def(
      "r2", [](py::handle y_true, py::handle y_pred) { return signal::r2(vector_arg(y_true, "r2: y_true"), vector_arg(y_pred, "r2: y_pred")); },
      py::arg("y_true"), py::arg("y_pred"));
  m.def(
      "rmse",
      [](py::handle y_true, py::handle y_pred) { return signal::rmse(vector_arg(y_true, "rmse: y_true"), vector_arg(y_pred, "rmse: y_pred")); },
      py::arg("y_true"), py::arg("y_pred"));
}

}  // namespace midhmi::python
