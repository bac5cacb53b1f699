// The classical classifiers on small cases checked by hand (LDA's boundary,
// KNN's votes and ties, a tree's best split), the random forest's
// determinism, the standardiser, and one suite that every classifier must
// pass: near-perfect accuracy on well-separated classes and chance level on
// labels that are pure noise.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "midhmi/core/error.hpp"
#include "midhmi/signal/classifiers/decision_tree.hpp"
#include "midhmi/signal/classifiers/knn.hpp"
#include "midhmi/signal/classifiers/lda.hpp"
#include "midhmi/signal/classifiers/make_classifier.hpp"
#include "midhmi/signal/classifiers/random_forest.hpp"
#include "midhmi/signal/classifiers/standardised_classifier.hpp"
#include "midhmi/signal/classifiers/standardiser.hpp"
#include "midhmi/signal/metrics.hpp"

namespace midhmi::signal {
namespace {

struct Dataset {
  Eigen::MatrixXd X;
  std::vector<int> y;
};

/// n samples, classes in turn (sample i has class i % K), each drawn from
/// N(means.row(k), L L^T).
Dataset gaussian_classes(const Eigen::MatrixXd& means, const Eigen::MatrixXd& L, int n, std::mt19937& rng) {
  std::normal_distribution<double> z(0.0, 1.0);
  const Eigen::Index d = means.cols();
  Dataset s{Eigen::MatrixXd(n, d), std::vector<int>(std::size_t(n))};
  Eigen::VectorXd e(d);
  for (int i = 0; i < n; ++i) {
    const int k = i % int(means.rows());
    for (Eigen::Index j = 0; j < d; ++j) e[j] = z(rng);
    s.X.row(i) = means.row(k) + (L * e).transpose();
    s.y[std::size_t(i)] = k;
  }
  return s;
}

Dataset isotropic_classes(const Eigen::MatrixXd& means, double sd, int n, std::mt19937& rng) {
  const Eigen::Index d = means.cols();
  return gaussian_classes(means, sd * Eigen::MatrixXd::Identity(d, d), n, rng);
}

double accuracy(const Classifier& c, const Dataset& s) { return classification_accuracy(s.y, c.predict_rows(s.X)); }

// ---------------------------------------------------------------- LDA

TEST(Lda, BoundaryOfAHandBuiltProblemWithCorrelatedFeatures) {
  // Each class is its mean plus the offsets +-u, +-v, u = (1, 0.5),
  // v = (0, 1): the sample means are exact, and each class's scatter is
  // 2 (u u^T + v v^T) = [[2, 1], [1, 2.5]]. Pooled over 2 classes and
  // divided by n - K = 6: S = [[4, 2], [2, 5]] / 6, S^-1 = 0.375 [[5, -2], [-2, 4]].
  // With mu0 = (0, 0), mu1 = (4, 2): w1 - w0 = S^-1 (4, 2) = (6, 0) and
  // b1 - b0 = -1/2 mu1 S^-1 mu1 = -12 (equal priors): the boundary is the
  // line x0 = 2, not the perpendicular bisector of the means.
  const Eigen::Vector2d mu0(0, 0), mu1(4, 2), u(1, 0.5), v(0, 1);
  Eigen::MatrixXd X(8, 2);
  std::vector<int> y;
  int row = 0;
  for (const auto& [mu, label] : {std::pair(mu0, 0), std::pair(mu1, 1)})
    for (const Eigen::Vector2d& off : {Eigen::Vector2d(u), Eigen::Vector2d(-u), Eigen::Vector2d(v), Eigen::Vector2d(-v)}) {
      X.row(row++) = (mu + off).transpose();
      y.push_back(label);
    }
  LdaClassifier lda(LdaClassifier::Params{.ridge = 0.0});
  lda.fit(X, y, 2);

  Eigen::Matrix2d S;
  S << 4, 2, 2, 5;
  S /= 6;
  EXPECT_TRUE(lda.covariance().isApprox(S, 1e-14)) << lda.covariance();
  EXPECT_TRUE(lda.means().row(1).transpose().isApprox(mu1, 1e-14));
  EXPECT_EQ(lda.priors(), Eigen::Vector2d(0.5, 0.5));
  const Eigen::Vector2d dw = (lda.coefficients().row(1) - lda.coefficients().row(0)).transpose();
  EXPECT_NEAR(dw[0], 6.0, 1e-12);
  EXPECT_NEAR(dw[1], 0.0, 1e-12);
  EXPECT_NEAR(lda.intercepts()[1] - lda.intercepts()[0], -12.0, 1e-12);

  // On the boundary, anywhere along it, the posterior is 1/2.
  for (const double x1 : {-10.0, 1.0, 7.0}) {
    const Eigen::VectorXd p = lda.predict_proba(Eigen::Vector2d(2.0, x1));
    EXPECT_NEAR(p[0], 0.5, 1e-12);
    EXPECT_NEAR(p[1], 0.5, 1e-12);
  }
  // Either side of it; (2.01, -5) is nearer mu0 but on class 1's side.
  EXPECT_EQ(lda.predict(Eigen::Vector2d(1.99, 5.0)), 0);
  EXPECT_EQ(lda.predict(Eigen::Vector2d(2.01, -5.0)), 1);
  // The posterior is the logistic of the discriminant difference 6 x0 - 12.
  EXPECT_NEAR(lda.predict_proba(Eigen::Vector2d(2.1, 3.0))[1], 1.0 / (1.0 + std::exp(-0.6)), 1e-12);

  // The default ridge (1e-6 of the mean variance) moves nothing visibly.
  LdaClassifier ridged;
  ridged.fit(X, y, 2);
  const Eigen::VectorXd d = ridged.discriminants(Eigen::Vector2d(2.0, 7.0));
  EXPECT_NEAR(d[1] - d[0], 0.0, 1e-4);
  EXPECT_NEAR(ridged.covariance()(0, 0) - S(0, 0), 1e-6 * S.trace() / 2, 1e-15);
}

TEST(Lda, RecoversTheBoundaryOfTwoGaussianBlobs) {
  // N(mu_k, Sigma), Sigma = [[1, 0.6], [0.6, 2]]: the Bayes boundary has
  // normal Sigma^-1 (mu1 - mu0) and, with equal priors, passes through the
  // midpoint of the means.
  std::mt19937 rng(11);
  Eigen::Matrix2d sigma;
  sigma << 1, 0.6, 0.6, 2;
  Eigen::MatrixXd means(2, 2);
  means << -1, 0, 1, 1;
  const Eigen::Matrix2d L = sigma.llt().matrixL();
  const Dataset s = gaussian_classes(means, L, 40000, rng);
  LdaClassifier lda;
  lda.fit(s.X, s.y, 2);

  const Eigen::Vector2d delta = (means.row(1) - means.row(0)).transpose();
  const Eigen::Vector2d normal = sigma.inverse() * delta;  // (3.4, -0.2) / 1.64
  const Eigen::Vector2d dw = (lda.coefficients().row(1) - lda.coefficients().row(0)).transpose();
  const double db = lda.intercepts()[1] - lda.intercepts()[0];
  // Direction: sampling error ~0.006 rad with 20000 samples a class.
  EXPECT_LT(std::acos(std::min(1.0, dw.normalized().dot(normal.normalized()))), 0.05);
  // Length: w carries Sigma^-1, so its size is estimated too (~1 %).
  EXPECT_NEAR(dw.norm() / normal.norm(), 1.0, 0.05);
  // Where the boundary cuts the segment mu0 -> mu1: halfway (error ~0.005).
  const Eigen::Vector2d mu0 = means.row(0).transpose();
  const double t = -(dw.dot(mu0) + db) / dw.dot(delta);
  EXPECT_NEAR(t, 0.5, 0.03);
  // The Bayes accuracy Phi(|delta|_Sigma / 2), here 0.842; +-0.002 sampling.
  const double bayes = 0.5 * std::erfc(-std::sqrt(delta.dot(normal)) / 2 / std::sqrt(2.0));
  EXPECT_NEAR(bayes, 0.842, 1e-3);  // Phi(sqrt(6.6 / 1.64) / 2)
  EXPECT_NEAR(accuracy(lda, s), bayes, 0.01);
}

TEST(Lda, AClassWithoutSamplesIsNeverPredicted) {
  std::mt19937 rng(5);
  Eigen::MatrixXd means(2, 2);
  means << 0, 0, 5, 5;
  Dataset s = isotropic_classes(means, 1.0, 200, rng);
  for (int& label : s.y) label *= 2;  // classes 0 and 2; class 1 is empty
  LdaClassifier lda;
  lda.fit(s.X, s.y, 3);
  EXPECT_EQ(lda.priors()[1], 0.0);
  EXPECT_EQ(lda.intercepts()[1], -std::numeric_limits<double>::infinity());
  const Eigen::VectorXd p = lda.predict_proba(Eigen::Vector2d(2.5, 2.5));  // between the two
  EXPECT_EQ(p[1], 0.0);
  EXPECT_NEAR(p.sum(), 1.0, 1e-12);
  for (const int label : lda.predict_rows(s.X)) EXPECT_NE(label, 1);
}

TEST(Lda, TheRidgeMakesCollinearFeaturesUsable) {
  std::mt19937 rng(6);
  Eigen::MatrixXd means(2, 1);
  means << 0, 4;
  const Dataset base = isotropic_classes(means, 1.0, 200, rng);
  // The same feature twice: a singular pooled covariance.
  Eigen::MatrixXd X(base.X.rows(), 2);
  X << base.X, base.X;
  LdaClassifier no_ridge(LdaClassifier::Params{.ridge = 0.0});
  EXPECT_THROW(no_ridge.fit(X, base.y, 2), InputError);
  EXPECT_FALSE(no_ridge.fitted());
  LdaClassifier lda;
  lda.fit(X, base.y, 2);
  EXPECT_GT(classification_accuracy(base.y, lda.predict_rows(X)), 0.9);  // Phi(2) = 0.977
  EXPECT_THROW(LdaClassifier(LdaClassifier::Params{.ridge = -1e-3}), ConfigError);
}

// ---------------------------------------------------------------- KNN

// Five points:  0: (0, 0) class 0    1: (1, 0) class 1    2: (0, 1) class 1
//               3: (3, 3) class 2    4: (3, 4) class 2
Dataset five_points() {
  Dataset s{Eigen::MatrixXd(5, 2), {0, 1, 1, 2, 2}};
  s.X << 0, 0, 1, 0, 0, 1, 3, 3, 3, 4;
  return s;
}

TEST(Knn, OneNeighbour) {
  const Dataset s = five_points();
  KnnClassifier knn(KnnClassifier::Params{.k = 1});
  knn.fit(s.X, s.y, 3);
  EXPECT_EQ(knn.predict(Eigen::Vector2d(0.1, 0.0)), 0);
  EXPECT_EQ(knn.predict(Eigen::Vector2d(0.9, 0.1)), 1);
  EXPECT_EQ(knn.predict(Eigen::Vector2d(2.9, 3.6)), 2);
  EXPECT_EQ(knn.predict_proba(Eigen::Vector2d(2.9, 3.6)), Eigen::Vector3d(0, 0, 1));
  // (0.5, 0) is 0.5 from points 0 and 1 exactly: the lower row, point 0, is nearest.
  EXPECT_EQ(knn.neighbours(Eigen::Vector2d(0.5, 0.0)), std::vector<int>{0});
  EXPECT_EQ(knn.predict(Eigen::Vector2d(0.5, 0.0)), 0);
}

TEST(Knn, ThreeNeighboursVote) {
  const Dataset s = five_points();
  KnnClassifier knn(KnnClassifier::Params{.k = 3});
  knn.fit(s.X, s.y, 3);
  // From (0, 0): point 0 at 0, points 1 and 2 at 1 (row order), then 3.
  EXPECT_EQ(knn.neighbours(Eigen::Vector2d(0, 0)), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(knn.predict(Eigen::Vector2d(0, 0)), 1);  // two votes for 1, one for 0
  const Eigen::VectorXd p = knn.predict_proba(Eigen::Vector2d(0, 0));
  EXPECT_DOUBLE_EQ(p[0], 1.0 / 3);
  EXPECT_DOUBLE_EQ(p[1], 2.0 / 3);
  EXPECT_EQ(p[2], 0.0);
  // From (2.5, 3): points 3 (0.25) and 4 (1.25), then point 2 (10.25).
  EXPECT_EQ(knn.predict(Eigen::Vector2d(2.5, 3.0)), 2);
}

TEST(Knn, TiedVotesGoToTheLowerClass) {
  const Dataset s = five_points();
  KnnClassifier knn(KnnClassifier::Params{.k = 2});
  knn.fit(s.X, s.y, 3);
  // Point 1 (class 1) is much nearer than point 0 (class 0), but the vote
  // is 1 : 1 and the documented rule picks the lower class.
  EXPECT_EQ(knn.neighbours(Eigen::Vector2d(0.9, 0.0)), (std::vector<int>{1, 0}));
  EXPECT_EQ(knn.predict(Eigen::Vector2d(0.9, 0.0)), 0);
  EXPECT_EQ(knn.predict_proba(Eigen::Vector2d(0.9, 0.0)), Eigen::Vector3d(0.5, 0.5, 0));
  // k = 4 at (3, 3.5): points 3 and 4 (class 2), then 2 and 1 (class 1): 2 : 2.
  KnnClassifier four(KnnClassifier::Params{.k = 4});
  four.fit(s.X, s.y, 3);
  EXPECT_EQ(four.neighbours(Eigen::Vector2d(3, 3.5)), (std::vector<int>{3, 4, 2, 1}));
  EXPECT_EQ(four.predict(Eigen::Vector2d(3, 3.5)), 1);
}

TEST(Knn, RejectsImpossibleK) {
  const Dataset s = five_points();
  EXPECT_THROW(KnnClassifier(KnnClassifier::Params{.k = 0}), ConfigError);
  KnnClassifier six(KnnClassifier::Params{.k = 6});
  EXPECT_THROW(six.fit(s.X, s.y, 3), ConfigError);
  EXPECT_FALSE(six.fitted());
}

// ------------------------------------------------------- decision tree

// Nine samples. Feature 1's best split is <= 5.5: left {0 0 0 1 0}, right
// {1 1 1 1}, 9 x weighted Gini = (5 - 17/5) + 0 = 1.6. Feature 0 (noise)
// does no better than 3.43 (at 5.5); feature 1's next best is 1.67 (at 3.5).
// Rows are shuffled so that nothing depends on their order.
Dataset nine_samples() {
  const double f0[9] = {3, 1, 4, 1, 5, 9, 2, 6, 5};
  const double f1[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const int label[9] = {0, 0, 0, 1, 0, 1, 1, 1, 1};
  const int order[9] = {4, 7, 0, 8, 2, 5, 1, 3, 6};
  Dataset s{Eigen::MatrixXd(9, 2), {}};
  for (int i = 0; i < 9; ++i) {
    s.X(i, 0) = f0[order[i]];
    s.X(i, 1) = f1[order[i]];
    s.y.push_back(label[order[i]]);
  }
  return s;
}

TEST(DecisionTree, DepthOneFindsTheBestGiniSplit) {
  const Dataset s = nine_samples();
  DecisionTree stump(DecisionTree::Params{.max_depth = 1});
  stump.fit(s.X, s.y, 2);
  ASSERT_EQ(stump.nodes().size(), 3u);
  const auto& root = stump.nodes()[0];
  EXPECT_EQ(root.feature, 1);
  EXPECT_EQ(root.threshold, 5.5);
  EXPECT_EQ(root.n_samples, 9);
  const auto& left = stump.nodes()[std::size_t(root.left)];
  const auto& right = stump.nodes()[std::size_t(root.right)];
  EXPECT_TRUE(left.is_leaf());
  EXPECT_EQ(left.n_samples, 5);
  EXPECT_DOUBLE_EQ(left.proba[0], 0.8);
  EXPECT_DOUBLE_EQ(left.proba[1], 0.2);
  EXPECT_EQ(right.n_samples, 4);
  EXPECT_EQ(right.proba, Eigen::Vector2d(0, 1));
  EXPECT_EQ(stump.depth(), 1);
  EXPECT_EQ(stump.predict(Eigen::Vector2d(100, 5.5)), 0);  // <= goes left
  EXPECT_EQ(stump.predict(Eigen::Vector2d(-100, 5.6)), 1);
}

TEST(DecisionTree, DepthZeroAndMinSamplesPerLeaf) {
  const Dataset s = nine_samples();
  DecisionTree leaf(DecisionTree::Params{.max_depth = 0});
  leaf.fit(s.X, s.y, 2);
  ASSERT_EQ(leaf.nodes().size(), 1u);
  EXPECT_DOUBLE_EQ(leaf.nodes()[0].proba[1], 5.0 / 9);
  EXPECT_EQ(leaf.predict(Eigen::Vector2d(0, 0)), 1);
  // Leaves of >= 5 samples: no split of 9 leaves 5 on both sides.
  DecisionTree five(DecisionTree::Params{.min_samples_leaf = 5});
  five.fit(s.X, s.y, 2);
  EXPECT_EQ(five.nodes().size(), 1u);
  // Leaves of >= 4: feature 1 at 5.5 (5 | 4) is still allowed and best.
  DecisionTree four(DecisionTree::Params{.max_depth = 1, .min_samples_leaf = 4});
  four.fit(s.X, s.y, 2);
  EXPECT_EQ(four.nodes()[0].feature, 1);
  EXPECT_EQ(four.nodes()[0].threshold, 5.5);
}

TEST(DecisionTree, GrowsUntilPureAndSplitsXorDespiteNoFirstGain) {
  // XOR: every first split leaves both halves 50 : 50 (no gain); the tree
  // must split anyway to separate the classes at depth 2.
  Dataset xor_set{Eigen::MatrixXd(4, 2), {0, 0, 1, 1}};
  xor_set.X << 0, 0, 1, 1, 0, 1, 1, 0;
  DecisionTree tree;
  tree.fit(xor_set.X, xor_set.y, 2);
  EXPECT_EQ(tree.depth(), 2);
  EXPECT_EQ(tree.n_leaves(), 4);
  EXPECT_EQ(accuracy(tree, xor_set), 1.0);
  // The first split examined, feature 0 at 0.5, wins the tie.
  EXPECT_EQ(tree.nodes()[0].feature, 0);
  EXPECT_EQ(tree.nodes()[0].threshold, 0.5);

  const Dataset s = nine_samples();
  DecisionTree full;
  full.fit(s.X, s.y, 2);
  EXPECT_EQ(accuracy(full, s), 1.0);
  for (const auto& n : full.nodes()) {
    if (n.is_leaf()) {
      EXPECT_EQ(n.proba.maxCoeff(), 1.0);
    }
  }
}

TEST(DecisionTree, ThresholdsBetweenAdjacentDoublesStillSeparate) {
  const double a = 1.0, b = std::nextafter(1.0, 2.0);
  Dataset s{Eigen::MatrixXd(2, 1), {0, 1}};
  s.X << a, b;
  DecisionTree tree;
  tree.fit(s.X, s.y, 2);
  EXPECT_EQ(tree.predict(Eigen::VectorXd::Constant(1, a)), 0);
  EXPECT_EQ(tree.predict(Eigen::VectorXd::Constant(1, b)), 1);
}

TEST(DecisionTree, BootstrapRowsCountWithTheirMultiplicity) {
  const Dataset s = nine_samples();
  DecisionTree leaf(DecisionTree::Params{.max_depth = 0});
  // Row 2 (label 0) three times, row 3 (label 1) once.
  ASSERT_EQ(s.y[2], 0);
  ASSERT_EQ(s.y[3], 1);
  leaf.fit_rows(s.X, s.y, 2, {2, 2, 2, 3});
  EXPECT_EQ(leaf.nodes()[0].n_samples, 4);
  EXPECT_EQ(leaf.nodes()[0].proba, Eigen::Vector2d(0.75, 0.25));
  EXPECT_THROW(leaf.fit_rows(s.X, s.y, 2, {}), ConfigError);
  EXPECT_THROW(leaf.fit_rows(s.X, s.y, 2, {9}), ConfigError);
  EXPECT_THROW(DecisionTree(DecisionTree::Params{.min_samples_leaf = 0}), ConfigError);
  EXPECT_THROW(DecisionTree(DecisionTree::Params{.max_depth = -1}), ConfigError);
}

// ------------------------------------------------------- random forest

/// Quadrants: class 1 where x0 x1 > 0, with a margin of 0.2 around the
/// axes, and three distractor features; no single split separates it.
Dataset quadrants(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Dataset s{Eigen::MatrixXd(n, 5), {}};
  for (int i = 0; i < n;) {
    const double x0 = u(rng), x1 = u(rng);
    if (std::abs(x0) < 0.2 || std::abs(x1) < 0.2) continue;
    s.X.row(i) << x0, x1, u(rng), u(rng), u(rng);
    s.y.push_back(x0 * x1 > 0 ? 1 : 0);
    ++i;
  }
  return s;
}

bool same_trees(const RandomForest& a, const RandomForest& b) {
  if (a.trees().size() != b.trees().size()) return false;
  for (std::size_t t = 0; t < a.trees().size(); ++t) {
    const auto &na = a.trees()[t].nodes(), &nb = b.trees()[t].nodes();
    if (na.size() != nb.size()) return false;
    for (std::size_t k = 0; k < na.size(); ++k)
      if (na[k].feature != nb[k].feature || na[k].threshold != nb[k].threshold || na[k].left != nb[k].left ||
          na[k].n_samples != nb[k].n_samples || na[k].proba != nb[k].proba)
        return false;
  }
  return true;
}

TEST(RandomForest, TheSameSeedGivesTheSameForestBitForBit) {
  std::mt19937 rng(21);
  const Dataset train = quadrants(400, rng), test = quadrants(200, rng);
  const RandomForest::Params p{.n_trees = 25, .seed = 1234};
  RandomForest a(p), b(p);
  a.fit(train.X, train.y, 2);
  b.fit(train.X, train.y, 2);
  EXPECT_TRUE(same_trees(a, b));
  for (Eigen::Index i = 0; i < test.X.rows(); ++i) {
    const Eigen::VectorXd x = test.X.row(i).transpose();
    ASSERT_EQ(a.predict_proba(x), b.predict_proba(x)) << "sample " << i;  // exact, not near
  }
  // Refitting the same object is no different from a fresh one.
  a.fit(train.X, train.y, 2);
  EXPECT_TRUE(same_trees(a, b));

  RandomForest other(RandomForest::Params{.n_trees = 25, .seed = 1235});
  other.fit(train.X, train.y, 2);
  EXPECT_FALSE(same_trees(a, other));
  // The trees differ from each other too (bootstrap and feature subsets).
  std::set<std::pair<int, double>> roots;
  for (const DecisionTree& t : a.trees()) roots.insert({t.nodes()[0].feature, t.nodes()[0].threshold});
  EXPECT_GT(roots.size(), 5u);
}

TEST(RandomForest, SeparatesQuadrantsThatNoStumpCan) {
  std::mt19937 rng(22);
  const Dataset train = quadrants(600, rng), test = quadrants(2000, rng);
  RandomForest forest(RandomForest::Params{.n_trees = 50, .seed = 3});
  forest.fit(train.X, train.y, 2);
  EXPECT_GT(accuracy(forest, test), 0.95);
  DecisionTree stump(DecisionTree::Params{.max_depth = 1});
  stump.fit(train.X, train.y, 2);
  EXPECT_LT(accuracy(stump, test), 0.7);  // any one split: about chance
  // max_features defaults to floor(sqrt(5)) = 2 features per split.
  const Eigen::VectorXd p = forest.predict_proba(test.X.row(0).transpose());
  EXPECT_NEAR(p.sum(), 1.0, 1e-12);
  EXPECT_THROW(RandomForest(RandomForest::Params{.n_trees = 0}), ConfigError);
  EXPECT_THROW(RandomForest(RandomForest::Params{.max_features = 0}), ConfigError);
}

// --------------------------------------------------------- standardiser

TEST(Standardiser, ZScoresWithTrainingStatistics) {
  Eigen::MatrixXd X(3, 3);
  X << 1, 10, 0.1,  //
      3, 10, 0.1,   //
      5, 10, 0.1;
  Standardiser z;
  z.fit(X);
  EXPECT_EQ(z.mean()[0], 3.0);
  EXPECT_DOUBLE_EQ(z.scale()[0], std::sqrt(8.0 / 3));  // population deviation
  // Constant features keep scale 1, even where the mean rounds (0.1).
  EXPECT_EQ(z.scale()[1], 1.0);
  EXPECT_EQ(z.scale()[2], 1.0);
  const Eigen::VectorXd t = z.transform(Eigen::Vector3d(5, 12, 0.1));
  EXPECT_DOUBLE_EQ(t[0], 2.0 / std::sqrt(8.0 / 3));
  EXPECT_EQ(t[1], 2.0);
  EXPECT_NEAR(t[2], 0.0, 1e-16);
  const Eigen::MatrixXd Z = z.transform_rows(X);
  EXPECT_NEAR(Z.col(0).mean(), 0.0, 1e-15);
  EXPECT_NEAR(Z.col(0).squaredNorm() / 3, 1.0, 1e-15);
  EXPECT_THROW(z.transform(Eigen::Vector2d(1, 2)), ConfigError);
  EXPECT_THROW(Standardiser().transform(Eigen::Vector2d(1, 2)), ConfigError);
  EXPECT_THROW(z.fit(Eigen::MatrixXd(0, 3)), InputError);
}

TEST(Standardiser, RescuesKnnFromAFeatureInOtherUnits) {
  // Two informative features (class means 8 apart, unit spread) and one
  // pure-noise feature in units 10^5 times larger: raw distances are the
  // noise's alone. After z-scoring the noise weighs like a feature.
  std::mt19937 rng(31);
  Eigen::MatrixXd means(3, 3);
  means << 0, 0, 0, 8, 0, 0, 0, 8, 0;
  Eigen::Matrix3d L = Eigen::Matrix3d::Identity();
  L(2, 2) = 1e5;
  const Dataset train = gaussian_classes(means, L, 600, rng), test = gaussian_classes(means, L, 3000, rng);
  KnnClassifier raw;
  raw.fit(train.X, train.y, 3);
  StandardisedClassifier z(std::make_unique<KnnClassifier>());
  z.fit(train.X, train.y, 3);
  EXPECT_LT(accuracy(raw, test), 0.45);  // chance is 1/3
  EXPECT_GT(accuracy(z, test), 0.95);
  // Fitted on the training set only: its statistics, not the test set's.
  EXPECT_TRUE(z.standardiser().mean().isApprox(train.X.colwise().mean().transpose()));
  EXPECT_EQ(z.name(), "KNN");
}

TEST(Standardiser, InPlaceGivesTheSameValuesAsACopy) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(3.0, 7.0);
  Eigen::MatrixXd X(41, 6);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = n(rng);
  Standardiser z;
  z.fit(X);
  const Eigen::MatrixXd copy = z.transform_rows(X);
  z.transform_rows_in_place(X);
  EXPECT_TRUE(X.cwiseEqual(copy).all());  // bit for bit
  Eigen::MatrixXd wrong(2, 5);
  EXPECT_THROW(z.transform_rows_in_place(wrong), ConfigError);
}

TEST(StandardisedClassifier, FittedOnZScoresItIsTheClassifierFittedOnTheFeatures) {
  // Several classifiers share one z-scored training set (the baselines):
  // the same predictions and probabilities, bit for bit, as each fitting its own.
  std::mt19937 rng(8);
  Eigen::MatrixXd means(3, 3);
  means << 0, 0, 0, 2, 0, 0, 0, 2, 0;
  Eigen::Matrix3d L = Eigen::Matrix3d::Identity();
  L(2, 2) = 40;
  const Dataset train = gaussian_classes(means, L, 200, rng), test = gaussian_classes(means, L, 300, rng);
  for (const char* name : {"LDA", "RF", "KNN"}) {
    StandardisedClassifier own(make_classifier(name));
    own.fit(train.X, train.y, 3);
    Standardiser z;
    z.fit(train.X);
    Eigen::MatrixXd zx = train.X;
    z.transform_rows_in_place(zx);
    StandardisedClassifier shared(make_classifier(name));
    shared.fit_standardised(z, zx, train.y, 3);
    for (Eigen::Index i = 0; i < test.X.rows(); ++i) {
      const Eigen::VectorXd x = test.X.row(i).transpose();
      ASSERT_EQ(shared.predict(x), own.predict(x)) << name << " sample " << i;
      ASSERT_TRUE(shared.predict_proba(x).cwiseEqual(own.predict_proba(x)).all()) << name << " sample " << i;
    }
    StandardisedClassifier unfitted(make_classifier(name));
    EXPECT_THROW(unfitted.fit_standardised(Standardiser(), zx, train.y, 3), ConfigError) << name;
    EXPECT_THROW(unfitted.fit_standardised(z, zx.leftCols(2), train.y, 3), ConfigError) << name;
  }
}

// ------------------------------------------- every classifier, one suite

struct Case {
  const char* name;
  bool standardised;
};

std::unique_ptr<Classifier> make(const Case& c) {
  auto inner = make_classifier(c.name);
  if (!c.standardised) return inner;
  return std::make_unique<StandardisedClassifier>(std::move(inner));
}

class EveryClassifier : public ::testing::TestWithParam<Case> {};

TEST_P(EveryClassifier, NearlyPerfectOnWellSeparatedClasses) {
  // Three classes 8 standard deviations apart: the Bayes error is about
  // 1e-4, so 98 % leaves room for any reasonable learner.
  std::mt19937 rng(41);
  Eigen::MatrixXd means(3, 4);
  means << 0, 0, 0, 0,  //
      8, 0, 0, 0,       //
      0, 8, 0, 0;
  const Dataset train = isotropic_classes(means, 1.0, 300, rng), test = isotropic_classes(means, 1.0, 3000, rng);
  auto c = make(GetParam());
  c->fit(train.X, train.y, 3);
  EXPECT_GT(accuracy(*c, test), 0.98);
  EXPECT_EQ(c->n_classes(), 3);
  EXPECT_EQ(c->n_features(), 4);
  for (Eigen::Index i = 0; i < 20; ++i) {
    const Eigen::VectorXd x = test.X.row(i).transpose();
    const Eigen::VectorXd p = c->predict_proba(x);
    ASSERT_EQ(p.size(), 3);
    EXPECT_NEAR(p.sum(), 1.0, 1e-12);
    EXPECT_GE(p.minCoeff(), 0.0);
    EXPECT_EQ(c->predict(x), argmax_lowest(p));
  }
}

TEST_P(EveryClassifier, ChanceLevelOnNoiseLabels) {
  // Labels independent of the features: on fresh test data each prediction
  // is right with probability exactly 1/3, whatever was learnt, so the
  // accuracy of 3000 is 1/3 +- 0.009 (one standard deviation); the bounds
  // are 7 standard deviations wide.
  std::mt19937 rng(42);
  std::normal_distribution<double> z(0.0, 1.0);
  std::uniform_int_distribution<int> label(0, 2);
  auto noise = [&](int n) {
    Dataset s{Eigen::MatrixXd(n, 4), std::vector<int>(std::size_t(n))};
    for (Eigen::Index i = 0; i < s.X.size(); ++i) s.X.data()[i] = z(rng);
    for (int& y : s.y) y = label(rng);
    return s;
  };
  const Dataset train = noise(300), test = noise(3000);
  auto c = make(GetParam());
  c->fit(train.X, train.y, 3);
  const double ca = accuracy(*c, test);
  EXPECT_GT(ca, 1.0 / 3 - 0.06);
  EXPECT_LT(ca, 1.0 / 3 + 0.06);
}

TEST_P(EveryClassifier, RejectsMisuseAndBadData) {
  auto c = make(GetParam());
  const Dataset s = five_points();
  EXPECT_FALSE(c->fitted());
  EXPECT_THROW(c->predict(Eigen::Vector2d(0, 0)), ConfigError);  // before fit
  EXPECT_THROW(c->fit(s.X, {0, 1}, 3), ConfigError);              // 5 rows, 2 labels
  EXPECT_THROW(c->fit(s.X, s.y, 0), ConfigError);
  EXPECT_THROW(c->fit(s.X, s.y, 2), InputError);  // label 2 of 2 classes
  EXPECT_THROW(c->fit(Eigen::MatrixXd(0, 2), {}, 2), InputError);
  Eigen::MatrixXd bad = s.X;
  bad(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(c->fit(bad, s.y, 3), InputError);

  c->fit(s.X, s.y, 3);
  EXPECT_TRUE(c->fitted());
  EXPECT_THROW(c->predict(Eigen::Vector3d(0, 0, 0)), ConfigError);
  EXPECT_THROW(c->predict(Eigen::Vector2d(0, std::numeric_limits<double>::infinity())), InputError);
  // A fit that fails forgets the previous one.
  EXPECT_THROW(c->fit(bad, s.y, 3), InputError);
  EXPECT_FALSE(c->fitted());
}

INSTANTIATE_TEST_SUITE_P(Baselines, EveryClassifier,
                         ::testing::Values(Case{"LDA", false}, Case{"KNN", false}, Case{"DT", false},
                                           Case{"RF", false}, Case{"LDA", true}, Case{"KNN", true},
                                           Case{"DT", true}, Case{"RF", true}),
                         [](const auto& info) {
                           return std::string(info.param.name) + (info.param.standardised ? "_standardised" : "");
                         });

TEST(MakeClassifier, KnowsTheFourNames) {
  for (const char* name : {"LDA", "KNN", "DT", "RF"}) EXPECT_EQ(make_classifier(name)->name(), name);
  EXPECT_THROW(make_classifier("SVM"), ConfigError);
  EXPECT_THROW(StandardisedClassifier(nullptr), ConfigError);
}

}  // namespace
}  // namespace midhmi::signal
