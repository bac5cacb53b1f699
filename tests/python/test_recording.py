"""Recordings from Python: files read into arrays and written back unchanged,
recordings built from arrays, the C++ validation's errors naming the array."""

import numpy as np
import pytest

import midhmi

STREAMS = ("emg", "hand_imu", "forearm_imu", "force", "mocap", "labels", "truth")
FIELDS = {"emg": ("t", "data"), "hand_imu": ("t", "acc", "gyro", "quat"), "forearm_imu": ("t", "acc", "gyro", "quat"),
          "force": ("t", "value"), "mocap": ("t", "position", "quat"), "labels": ("t_start", "t_end", "gesture")}


def assert_same(a, b):
    assert a.streams() == b.streams()
    for k in ("subject", "session", "device", "notes"):
        assert getattr(a, k) == getattr(b, k)
    for s, fields in FIELDS.items():
        x, y = getattr(a, s), getattr(b, s)
        if x is None:
            assert y is None
            continue
        for f in fields:
            u, v = getattr(x, f), getattr(y, f)
            assert (u is None) == (v is None), (s, f)
            if u is not None:
                assert u.dtype == v.dtype and np.array_equal(u, v), (s, f)
    assert a.labels.names == b.labels.names
    assert a.hand_imu.gravity == b.hand_imu.gravity and a.emg.rate_hz == b.emg.rate_hz
    assert sorted(a.truth.series) == sorted(b.truth.series)
    for k in a.truth.series:
        assert np.array_equal(a.truth.series[k], b.truth.series[k])
    for k in a.truth.constants:
        assert np.array_equal(a.truth.constants[k], b.truth.constants[k])


def test_a_file_reads_into_arrays_of_the_documented_dtypes(myo_sessions):
    r = midhmi.read_recording(myo_sessions[0])
    assert r.streams() == list(STREAMS)  # the simulator writes every stream
    assert r.emg.data.dtype == np.float32 and r.emg.data.shape == (len(r.emg.t), 8)
    assert r.emg.t.dtype == np.float64 and r.emg.rate_hz == 200.0
    assert np.all(np.diff(r.emg.t) > 0)
    for imu in (r.hand_imu, r.forearm_imu):
        assert imu.quat.shape == (len(imu.t), 4) and imu.quat.dtype == np.float64
        np.testing.assert_allclose(np.linalg.norm(imu.quat, axis=1), 1.0, atol=1e-9)
    assert r.labels.gesture.dtype == np.int32
    assert r.labels.names == ["Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"]
    assert r.truth.series["hand_stationary"].shape == (len(r.truth.t), 1)
    assert r.truth.constants["q_offset"].shape == (4,)
    assert r.subject and r.session == "session1"


def test_a_recording_round_trips_through_a_file(myo_sessions, tmp_path):
    r = midhmi.read_recording(myo_sessions[1])
    midhmi.write_recording(tmp_path / "copy.h5", r)
    assert_same(r, midhmi.read_recording(tmp_path / "copy.h5"))


def test_a_recording_built_from_arrays_round_trips(tmp_path, rng):
    n, m = 400, 100
    t = np.arange(n) / 2000.0
    q = rng.normal(size=(m, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    ti = np.arange(m) / 400.0
    r = midhmi.Recording(
        subject="P7", session="s2", device="test", notes="from arrays",
        emg=midhmi.EmgStream(t, rng.normal(0, 50, (n, 16)).astype(np.float32), rate_hz=2000, layout="2x8", pitch_mm=10),
        hand_imu=midhmi.ImuStream(ti, acc=rng.normal(size=(m, 3)), gyro=rng.normal(size=(m, 3)), quat=q, gravity="removed"),
        forearm_imu=midhmi.ImuStream(ti, quat=q[::-1].copy()),
        force=midhmi.ForceStream(np.arange(5) / 10.0, [0.0, 1.5, 2.0, 2.5, 0.25]),
        mocap=midhmi.MocapStream(ti, rng.normal(size=(m, 3)), q),
        labels=midhmi.LabelStream([0.0, 0.1], [0.1, 0.2], np.array([0, 1]), ["Re", "CG"]),  # int64 indices are fine
        truth=midhmi.TruthStream(ti, series={"hand_stationary": np.ones((m, 1))}, constants={"q_offset": [1.0, 0, 0, 0]}))
    assert r.streams() == list(STREAMS)
    midhmi.write_recording(tmp_path / "built.h5", r)
    back = midhmi.read_recording(str(tmp_path / "built.h5"))
    assert back.emg.layout == "2x8" and back.emg.pitch_mm == 10 and back.hand_imu.gravity == "removed"
    assert back.forearm_imu.acc is None and back.forearm_imu.gyro is None
    assert np.array_equal(back.emg.data, r.emg.data) and np.array_equal(back.forearm_imu.quat, r.forearm_imu.quat)
    assert np.array_equal(back.labels.gesture, [0, 1]) and back.labels.gesture.dtype == np.int32
    assert back.force.value.tolist() == [0.0, 1.5, 2.0, 2.5, 0.25]
    assert midhmi.Recording(emg=r.emg, labels=r.labels).streams() == ["emg", "labels"]


def small_recording():
    t = np.arange(10) / 2000.0
    return midhmi.Recording(emg=midhmi.EmgStream(t, np.zeros((10, 4), np.float32)))


@pytest.mark.parametrize("change, message", [
    (lambda r: setattr(r.emg, "data", r.emg.data.astype(np.float64)), "recording.emg.data has dtype float64, expected float32"),
    (lambda r: setattr(r.emg, "t", r.emg.t.astype(np.float32)), "recording.emg.t has dtype float32, expected float64"),
    (lambda r: setattr(r.emg, "data", r.emg.data[:9]), "recording.emg.data has 9 rows, recording.emg.t has 10"),
    (lambda r: setattr(r.emg, "data", r.emg.data[:, 0]), "recording.emg.data has shape (10,), expected (N, C)"),
    (lambda r: r.emg.data.__setitem__((3, 2), np.nan), "recording: stream 'emg': data[3, 2] is nan"),
    (lambda r: r.emg.t.__setitem__(4, r.emg.t[3]), "recording: stream 'emg': t[4]"),
    (lambda r: setattr(r, "hand_imu", midhmi.ImuStream([0.0, 0.1], acc=np.zeros((2, 2)))), "recording.hand_imu.acc has shape (2, 2), expected (N, 3)"),
    (lambda r: setattr(r, "labels", midhmi.LabelStream([0.0], [1.0], [0.5], ["Re"])), "recording.labels.gesture has dtype float64"),
    (lambda r: setattr(r, "labels", midhmi.LabelStream([0.0], [1.0], [3], ["Re"])), "recording: stream 'labels': gesture[0] = 3 is out of range"),
])
def test_bad_arrays_are_refused_naming_them(tmp_path, change, message):
    r = small_recording()
    change(r)
    with pytest.raises(midhmi.InputError) as e:
        midhmi.write_recording(tmp_path / "bad.h5", r)
    assert message in str(e.value)
    assert isinstance(e.value, ValueError) and isinstance(e.value, midhmi.Error)
    assert not (tmp_path / "bad.h5").exists() and not (tmp_path / "bad.h5.partial").exists()
    with pytest.raises(midhmi.InputError):
        midhmi.validate_recording(r)


def test_a_missing_file_is_an_input_error_naming_it(tmp_path):
    with pytest.raises(midhmi.InputError, match="nothere.h5"):
        midhmi.read_recording(tmp_path / "nothere.h5")


def test_the_old_imu_names_still_reach_the_streams_with_a_warning():
    r = midhmi.Recording()
    with pytest.warns(DeprecationWarning, match="Recording.imu_hand is now Recording.hand_imu"):
        r.imu_hand = "hand stream"
    assert r.hand_imu == "hand stream"
    with pytest.warns(DeprecationWarning, match="Recording.imu_forearm is now Recording.forearm_imu"):
        assert r.imu_forearm is None
