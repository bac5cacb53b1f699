"""Features and classifiers from Python: the C++ features equal a NumPy
reference written here from their definitions (docs/baselines.md), for
float32 and float64 windows in LibEMG's layout; the classifiers against
known answers and NumPy."""

import numpy as np
import pytest

import midhmi

ZC, SSC = 4.0, 30.0  # thresholds: uV and uV^2


def reference(name, w):
    """One feature per channel of windows [n, C, T], from its definition, in float64."""
    x = w.astype(np.float64)
    d = np.diff(x, axis=2)
    if name == "MAV":
        return np.abs(x).mean(axis=2)
    if name == "RMS":
        return np.sqrt((x * x).mean(axis=2))
    if name == "WL":
        return np.abs(d).sum(axis=2)
    if name == "ZC":
        a, b = x[..., :-1], x[..., 1:]
        crosses = ((a > 0) & (b < 0)) | ((a < 0) & (b > 0))
        return (crosses & (np.abs(a - b) >= ZC)).sum(axis=2).astype(np.float64)
    if name == "SSC":
        return ((x[..., 1:-1] - x[..., :-2]) * (x[..., 1:-1] - x[..., 2:]) >= SSC).sum(axis=2).astype(np.float64)
    if name == "VAR":
        return x.var(axis=2, ddof=1)
    raise KeyError(name)


@pytest.fixture(params=[np.float32, np.float64])
def windows(request, rng):
    w = rng.normal(0, 10, (40, 6, 30)).astype(request.param)
    w[0, 0, :5] = 0.0  # zeros have no sign: no crossings there
    w[1, 2, 10:20] = 3.0  # a flat stretch
    return w


def test_every_feature_equals_the_numpy_reference(windows):
    assert midhmi.FEATURES == ("MAV", "RMS", "WL", "ZC", "SSC", "VAR")
    for name in midhmi.FEATURES:
        threshold = {"ZC": ZC, "SSC": SSC}.get(name)
        got = midhmi.feature(name, windows, threshold=threshold)
        assert got.shape == windows.shape[:2] and got.dtype == np.float64
        want = reference(name, windows)
        if name in ("ZC", "SSC"):
            assert np.array_equal(got, want), name  # counts: exactly
        else:
            np.testing.assert_allclose(got, want, rtol=1e-12, err_msg=name)
        # One window [C, T] gives that window's C values, the same numbers.
        assert np.array_equal(midhmi.feature(name, windows[3], threshold=threshold), got[3])


def test_the_hudgins_set_in_libemg_order_and_layout(windows):
    fe = midhmi.FeatureExtractor("HTD", zc_threshold=ZC, ssc_threshold=SSC)
    assert fe.features == midhmi.feature_group("HTD") == ["MAV", "ZC", "SSC", "WL"]
    c = windows.shape[1]
    X = fe.extract(windows)
    assert X.shape == (len(windows), 4 * c) and fe.size(c) == 4 * c
    assert fe.names(c)[:2] == ["MAV_ch0", "MAV_ch1"] and fe.names(c)[c] == "ZC_ch0" and fe.names(c)[-1] == "WL_ch%d" % (c - 1)
    # Feature-major: every channel of MAV, then of ZC, ...; LibEMG's dict holds the same blocks.
    by_name = fe.extract_features(windows)
    assert list(by_name) == fe.features
    for k, name in enumerate(fe.features):
        assert np.array_equal(X[:, k * c:(k + 1) * c], by_name[name])
        assert np.array_equal(by_name[name], midhmi.feature(name, windows, threshold={"ZC": ZC, "SSC": SSC}.get(name)))
    assert np.array_equal(fe.extract(windows[5]), X[5])
    custom = midhmi.FeatureExtractor(["RMS", "VAR"])
    assert np.array_equal(custom.extract(windows)[:, c:], midhmi.feature("VAR", windows))


def test_float32_windows_give_their_float64_values(windows):
    w32 = windows.astype(np.float32)
    fe = midhmi.FeatureExtractor("HTD", zc_threshold=ZC, ssc_threshold=SSC)
    assert np.array_equal(fe.extract(w32), fe.extract(w32.astype(np.float64)))


def test_bad_windows_and_options_are_errors_naming_them(rng):
    w = rng.normal(0, 1, (3, 2, 10))
    with pytest.raises(midhmi.ConfigError, match="ZC needs zc_threshold"):
        midhmi.FeatureExtractor("HTD", ssc_threshold=1.0)
    with pytest.raises(midhmi.ConfigError, match="unknown feature group 'HDT' \\(known: HTD, MAV, RMS, WL, ZC, SSC, VAR\\)"):
        midhmi.FeatureExtractor("HDT")
    with pytest.raises(midhmi.ConfigError, match="threshold must be finite and >= 0"):
        midhmi.feature("ZC", w, threshold=-1.0)
    with pytest.raises(midhmi.InputError, match="windows has dtype int64, expected float32 or float64"):
        midhmi.feature("MAV", w.astype(np.int64))
    with pytest.raises(midhmi.InputError, match="^feature: windows has shape \\(60,\\), expected \\(n, C, T\\)$"):
        midhmi.feature("MAV", w.ravel())
    bad = w.copy()
    bad[2, 1, 7] = np.inf
    with pytest.raises(midhmi.InputError, match="windows\\[2, 1, 7\\] is infinite"):
        midhmi.feature("MAV", bad)
    with pytest.raises(midhmi.InputError, match="VAR: window of 2 channels x 1 samples"):
        midhmi.feature("VAR", w[:, :, :1])


def blobs(rng, n=60, d=3, k=3):
    centres = np.eye(k, d) * 10
    y = np.arange(n) % k
    return centres[y] + rng.normal(0, 1, (n, d)), y


def test_classifiers_separate_separable_classes(rng):
    X, y = blobs(rng)
    Xt, yt = blobs(rng)
    for clf in [midhmi.LdaClassifier(), midhmi.KnnClassifier(k=3), midhmi.DecisionTree(), midhmi.RandomForest(n_trees=10, seed=3),
                midhmi.StandardisedClassifier(midhmi.KnnClassifier(k=1)), midhmi.make_classifier("LDA")]:
        clf.fit(X, y)
        assert clf.fitted and clf.n_classes == 3 and clf.n_features == 3
        p = clf.predict(Xt)
        assert p.dtype == np.int64 and midhmi.classification_accuracy(yt, p) == 1.0, clf.name
        proba = clf.predict_proba(Xt)
        assert proba.shape == (len(Xt), 3)
        np.testing.assert_allclose(proba.sum(axis=1), 1.0)
        assert np.array_equal(proba.argmax(axis=1), p)
        assert clf.predict(Xt[0]) == p[0]


def test_classifiers_against_numpy(rng):
    X, y = blobs(rng, n=30)
    knn = midhmi.KnnClassifier(k=4)
    knn.fit(X, y)
    q = rng.normal(0, 5, 3)
    assert knn.neighbours(q) == list(np.argsort(np.linalg.norm(X - q, axis=1), kind="stable")[:4])
    s = midhmi.StandardisedClassifier(midhmi.LdaClassifier())
    s.fit(X, y)
    np.testing.assert_allclose(s.mean, X.mean(axis=0), rtol=1e-14)
    np.testing.assert_allclose(s.scale, X.std(axis=0), rtol=1e-12)
    lda = midhmi.LdaClassifier(ridge=0.0)
    lda.fit(X, y)
    means = np.stack([X[y == k].mean(axis=0) for k in range(3)])
    pooled = sum((X[y == k] - means[k]).T @ (X[y == k] - means[k]) for k in range(3)) / (len(X) - 3)
    np.testing.assert_allclose(lda.means, means, rtol=1e-12)
    np.testing.assert_allclose(lda.covariance, pooled, rtol=1e-10)
    np.testing.assert_allclose(lda.coefficients, np.linalg.solve(pooled, means.T).T, rtol=1e-8)
    a = midhmi.RandomForest(n_trees=7, seed=9)
    b = midhmi.RandomForest(n_trees=7, seed=9)
    a.fit(X, y)
    b.fit(X, y)
    assert np.array_equal(a.predict_proba(X), b.predict_proba(X)) and a.n_trees == 7
    p = np.array([0, 1, 1, 2, 2, 2])
    assert np.array_equal(midhmi.confusion_matrix([0, 1, 2, 2, 2, 1], p, 3), [[1, 0, 0], [0, 1, 1], [0, 1, 2]])


def test_classifier_errors_name_the_argument(rng):
    X, y = blobs(rng)
    lda = midhmi.LdaClassifier()
    with pytest.raises(midhmi.InputError, match="LDA.fit: y has 59 labels, X has 60 rows"):
        lda.fit(X, y[:-1])
    with pytest.raises(midhmi.InputError, match="LDA.fit: y has dtype float64, expected an integer type"):
        lda.fit(X, y.astype(float))
    bad = X.copy()
    bad[4, 1] = np.nan
    with pytest.raises(midhmi.InputError, match="LDA.fit: X\\[4, 1\\] is nan"):
        lda.fit(bad, y)
    with pytest.raises(midhmi.ConfigError):
        midhmi.KnnClassifier(k=0)
    with pytest.raises(midhmi.ConfigError, match="predict"):
        midhmi.KnnClassifier().predict(X)


def test_the_libemg_mapping_of_docs_python_md(windows):
    """LibEMG's definitions (its FeatureExtractor, written out here): MAV, RMS, WL equal; ZC without a
    threshold is midhmi's ZC at threshold 0; SSC_threshold is ssc_threshold; VAR divides by T, midhmi's by T - 1."""
    x = windows.astype(np.float64)
    sign_steps = np.diff(np.sign(x), axis=2)
    libemg_zc = ((sign_steps == 2) | (sign_steps == -2)).sum(axis=2)
    assert np.array_equal(midhmi.feature("ZC", windows, threshold=0.0), libemg_zc)
    libemg_ssc = ((x[..., 1:-1] - x[..., :-2]) * (x[..., 1:-1] - x[..., 2:]) >= SSC).sum(axis=2)
    assert np.array_equal(midhmi.feature("SSC", windows, threshold=SSC), libemg_ssc)
    t = windows.shape[2]
    np.testing.assert_allclose(midhmi.feature("VAR", windows) * (t - 1) / t, np.var(x, axis=2), rtol=1e-12)
    np.testing.assert_allclose(midhmi.feature("MAV", windows), np.mean(np.abs(x), 2), rtol=1e-12)
