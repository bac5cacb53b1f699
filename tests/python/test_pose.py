"""Hand pose over arrays: every detector and estimator gives what `midhmi
pose` gives on the same samples (its CSV, whose text reads back to the same
doubles), and
bad arrays are errors naming them."""

import csv

import numpy as np
import pytest

import midhmi
from conftest import run_cli

COLUMNS = ("t", "px", "py", "pz", "qw", "qx", "qy", "qz", "alpha", "s")


@pytest.fixture(scope="module")
def hand(armband_session):
    r = midhmi.read_recording(armband_session)
    h = r.hand_imu
    stationary = (r.truth.series["hand_stationary"][:, 0] > 0.5).astype(np.int8)
    assert len(r.truth.t) == len(h.t)
    return h, stationary


def write_imu_csv(path, h, stationary):
    with open(path, "w") as f:
        f.write("t,ax,ay,az,gx,gy,gz,qw,qx,qy,qz,stationary\n")
        for k in range(len(h.t)):
            values = [h.t[k], *h.acc[k], *h.gyro[k], *h.quat[k]]
            f.write(",".join(repr(float(v)) for v in values) + ",%d\n" % stationary[k])


def as_rows(p):
    return np.column_stack([p["t"], p["position"], p["orientation"], p["alpha"], p["stationary"].astype(float)])


@pytest.mark.parametrize("detector, estimator", [("shoe", "soft-zupt"), ("ared", "soft-zupt"), ("mav", "naive"),
                                                 ("labels", "soft-zupt"), ("shoe", "ekf")])
def test_the_pose_equals_the_command_line(hand, detector, estimator, tmp_path):
    h, stationary = hand
    write_imu_csv(tmp_path / "imu.csv", h, stationary)
    run_cli("pose", "--input", tmp_path / "imu.csv", "--output", tmp_path / "pose.csv", "--attitude", "quaternion",
            "--detector", "column" if detector == "labels" else detector, "--estimator", estimator, "--window", 0.05,
            "--q-offset", "0.9238795325112867,0,0,0.3826834323650898")
    with open(tmp_path / "pose.csv") as f:
        rows = list(csv.reader(f))
    assert tuple(rows[0]) == COLUMNS
    # `midhmi pose` takes the rate from the median sample interval.
    rate = 1.0 / np.sort(np.diff(h.t))[(len(h.t) - 1) // 2]
    est = midhmi.HandPoseEstimator(rate_hz=rate, detector=detector, estimator=estimator, attitude="quaternion",
                                   q_offset=[0.9238795325112867, 0, 0, 0.3826834323650898],
                                   detector_params=None if detector == "labels" else {"window_s": 0.05})
    # In two blocks: the estimator keeps its state between calls.
    half = len(h.t) // 2
    p = [est.update(h.t[s], h.acc[s], h.gyro[s], h.quat[s], stationary=stationary[s]) for s in (slice(0, half), slice(half, None))]
    ours = np.vstack([as_rows(p[0]), as_rows(p[1])])
    assert ours.shape == (len(rows) - 1, len(COLUMNS))
    assert p[0]["valid"].all() and p[1]["valid"].all()
    for i, row in enumerate(rows[1:]):
        for j, text in enumerate(row):
            if ours[i, j] != float(text):
                # As in test_decoder: `midhmi` runs its own copy of the header-defined ZuptEkf.
                assert estimator == "ekf", (COLUMNS[j], i, repr(ours[i, j]), text)
                assert abs(ours[i, j] - float(text)) <= 1e-9 * abs(float(text)) + 1e-15, (COLUMNS[j], i, repr(ours[i, j]), text)
    if detector == "labels":
        assert np.array_equal(ours[:, 9], stationary[:len(ours)] > 0)
    est.reset()
    again = est.update(h.t, h.acc, h.gyro, h.quat, stationary=stationary)
    assert np.array_equal(as_rows(again), ours)


def test_the_mlp_detector_needs_a_model_with_one(tmp_path, hand):
    h, stationary = hand
    model = str(midhmi.default_model_for(64))
    p = midhmi.HandPoseEstimator(detector="mlp", model=model, attitude="quaternion").update(h.t[:500], h.acc[:500], h.gyro[:500], h.quat[:500])
    assert p["position"].shape == (500, 3)
    with pytest.raises(midhmi.ConfigError, match="the detector 'mlp' needs model="):
        midhmi.HandPoseEstimator(detector="mlp")


def test_bad_arrays_and_parameters_are_errors_naming_them(hand):
    h, _ = hand
    est = midhmi.HandPoseEstimator(attitude="quaternion")
    with pytest.raises(midhmi.InputError, match="^HandPoseEstimator.update: acc has shape \\(10, 4\\), expected \\(N, 3\\)$"):
        est.update(h.t[:10], h.quat[:10], h.gyro[:10], h.quat[:10])
    with pytest.raises(midhmi.InputError, match="^HandPoseEstimator.update: gyro has 9 rows, t has 10$"):
        est.update(h.t[:10], h.acc[:10], h.gyro[:9], h.quat[:10])
    t = h.t[:10][::-1].copy()
    with pytest.raises(midhmi.InputError, match="^HandPoseEstimator.update: t\\[1\\] = .* does not increase"):
        est.update(t, h.acc[:10], h.gyro[:10], h.quat[:10])
    q = h.quat[:10].copy()
    q[6] = 0
    with pytest.raises(midhmi.InputError, match="^HandPoseEstimator.update: quat\\[6\\]: "):
        est.update(h.t[:10], h.acc[:10], h.gyro[:10], q)
    with pytest.raises(midhmi.ConfigError, match="the attitude source 'quaternion' needs quat"):
        est.update(h.t[:10], h.acc[:10], h.gyro[:10])
    with pytest.raises(midhmi.ConfigError, match="unknown option 'treshold' \\(known: window_s, sigma_acc, sigma_gyro, threshold, gravity\\)"):
        midhmi.HandPoseEstimator(detector_params={"treshold": 3})
    with pytest.raises(midhmi.ConfigError, match="unknown stationarity detector 'zupt'"):
        midhmi.HandPoseEstimator(detector="zupt")
    assert midhmi.POSE_PARAMETERS["ekf"]["zero_rate_update"] is False
