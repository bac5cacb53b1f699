"""Calibration of q_offset from arrays: exactly what `midhmi calibrate`
computes from the same samples in CSV files, the simulator's true offset
recovered, the covariance behind sigma_deg, and errors naming the array."""

import json

import numpy as np
import pytest

import midhmi
from conftest import run_cli


def write_orientations(path, t, q):
    with open(path, "w") as f:
        f.write("t,qw,qx,qy,qz\n")
        for k in range(len(t)):
            f.write(",".join(repr(float(v)) for v in (t[k], *q[k])) + "\n")


def angle_deg(a, b):
    return np.degrees(2 * np.arccos(min(1.0, abs(float(np.dot(a, b))))))


@pytest.fixture(scope="module")
def orientations(armband_session):
    r = midhmi.read_recording(armband_session)
    return r.hand_imu.t, r.hand_imu.quat, r.mocap.t, r.mocap.quat, r.truth.constants["q_offset"]


@pytest.mark.parametrize("options, flags", [({}, []),
                                            ({"estimate_mount": True, "huber_deg": 1.0}, ["--estimate-mount", "--huber-deg", 1])])
def test_calibrate_equals_the_command_line(orientations, tmp_path, options, flags):
    ti, qi, tm, qm, truth = orientations
    write_orientations(tmp_path / "imu.csv", ti, qi)
    write_orientations(tmp_path / "mocap.csv", tm, qm)
    done = run_cli("calibrate", "--imu", tmp_path / "imu.csv", "--mocap", tmp_path / "mocap.csv", *flags)
    cli = json.loads(done.stdout)
    r = midhmi.calibrate(ti, qi, tm, qm, **options)
    assert done.stderr == "".join("midhmi calibrate: warning: %s\n" % w for w in r["warnings"])
    assert r["q_offset"].tolist() == cli["q_offset"]  # bit for bit: the JSON numbers round-trip
    for k in ("rms_deg", "inlier_rms_deg", "max_deg", "samples"):
        assert r[k] == cli[k], k
    assert r["inlier_fraction"] == cli["inliers"]
    assert r["sigma_deg"].tolist() == cli["sigma_deg"]
    if options.get("estimate_mount"):
        # The simulated hand turns too little to separate the mount from the offset: the same answer as the CLI is all.
        assert r["q_mount"].tolist() == cli["q_mount"] and r["sigma_mount_deg"].tolist() == cli["sigma_mount_deg"]
        assert r["q_mount_covariance"].shape == (3, 3)
    else:
        assert r["q_mount"] is None and r["q_mount_covariance"] is None
        assert angle_deg(r["q_offset"], truth) < 0.2
        assert r["converged"] and r["warnings"] == []
    cov = r["q_offset_covariance"]
    assert np.allclose(cov, cov.T) and np.all(np.linalg.eigvalsh(cov) > 0)
    np.testing.assert_allclose(np.degrees(np.sqrt(np.diag(cov))), r["sigma_deg"], rtol=1e-12)


def test_what_cannot_be_estimated_is_the_command_line_s_error(orientations, tmp_path):
    ti, qi, tm, qm, _ = orientations
    write_orientations(tmp_path / "imu.csv", ti, qi)
    write_orientations(tmp_path / "mocap.csv", tm, qm)
    cli = run_cli("calibrate", "--imu", tmp_path / "imu.csv", "--mocap", tmp_path / "mocap.csv", "--estimate-time-offset", check=False)
    assert cli.returncode == 2  # InputError
    with pytest.raises(midhmi.InputError) as e:
        midhmi.calibrate(ti, qi, tm, qm, estimate_time_offset=True)
    assert cli.stderr == "midhmi calibrate: error: %s\n" % e.value
    assert "angular rates of the two streams correlate" in str(e.value)


def test_bad_orientations_are_errors_naming_them(orientations):
    ti, qi, tm, qm, _ = orientations
    with pytest.raises(midhmi.InputError, match="^calibrate: imu_q has 99 rows, calibrate: imu_t has 100$"):
        midhmi.calibrate(ti[:100], qi[:99], tm, qm)
    q = qm.copy()
    q[3] = 0.0
    with pytest.raises(midhmi.InputError, match="^calibrate: mocap_q\\[3\\]: "):
        midhmi.calibrate(ti, qi, tm, q)
    t = tm.copy()
    t[7] = t[6]
    with pytest.raises(midhmi.InputError, match="^calibrate: mocap_t\\[7\\] = .* does not increase"):
        midhmi.calibrate(ti, qi, t, qm)
    with pytest.raises(midhmi.InputError, match="^calibrate: imu_q has dtype float32, expected float64$"):
        midhmi.calibrate(ti, qi.astype(np.float32), tm, qm)
    with pytest.raises(midhmi.ConfigError, match="unknown option 'huber'"):
        midhmi.calibrate(ti, qi, tm, qm, huber=3)
    with pytest.raises(midhmi.InputError):  # DegenerateData: too few paired samples
        midhmi.calibrate(ti[:5], qi[:5], tm[:5], qm[:5])
