"""The Decoder from Python: a recording decoded here gives `midhmi decode`'s
CSV (the same columns, the same numbers: the CSV's text reads back to the
same doubles); blocks pushed through the session merge give exactly what a whole
decode gives; pushes report admissions; bad arrays and options are errors
that name them."""

import csv
import math

import numpy as np
import pytest

import midhmi
from conftest import default_model, run_cli


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_equals_cli_csv(out, columns, path, rtol=0.0):
    """`out` is the CSV's numbers: its text is the shortest that reads back to the same double, so they are equal
    exactly, or within `rtol` of the CSV's value (and 1e-15 absolute)."""
    header, rows = read_csv(path)
    assert header == columns
    assert list(out) == columns
    assert len(rows) == len(out["t"]) > 0
    for j, name in enumerate(header):
        for i, row in enumerate(rows):
            theirs = float(row[j])
            if out[name][i] != theirs and not (math.isnan(theirs) and math.isnan(out[name][i])):
                assert rtol > 0 and abs(out[name][i] - theirs) <= rtol * abs(theirs) + 1e-15, (name, i, repr(out[name][i]), row[j])


@pytest.mark.parametrize("which", ["myo", "armband"])
@pytest.mark.parametrize("estimator", ["soft-zupt", "ekf"])
def test_decode_equals_the_command_line(which, estimator, myo_sessions, armband_session, tmp_path):
    recording = myo_sessions[0] if which == "myo" else armband_session
    r = midhmi.read_recording(recording)
    model = default_model(r.emg.channels)
    run_cli("decode", "--model", model, "--recording", recording, "--out", tmp_path / "cli.csv", "--estimator", estimator)
    d = midhmi.Decoder(model, pose_estimator=estimator)
    out = d.decode(r)
    assert d.columns == midhmi.output_columns(d.class_names)
    # The `midhmi` executable holds its own copy of the header-defined ZuptEkf
    # (its vtable is exported and interposes the library's), which differs in
    # the last bits of a position now and then (differences of about 1e-17 m).
    # Everything else is exact.
    assert_equals_cli_csv(out, d.columns, tmp_path / "cli.csv", rtol=0.0 if estimator == "soft-zupt" else 1e-9)
    # A path decodes as the same recording, and decode starts a new session each time: bit for bit.
    again = d.decode(recording)
    for c in d.columns:
        assert np.array_equal(again[c], out[c]), c
    assert d.stats["windows"] == len(out["t"])
    assert d.stats["emg_samples"] == len(r.emg.t)


def blocks(r, seconds):
    """The recording's streams cut at the same times into blocks."""
    e, h, f = r.emg, r.hand_imu, r.forearm_imu
    edges = np.arange(0.0, e.t[-1] + seconds, seconds)
    for a, b in zip(edges[:-1], edges[1:]):
        me, mh, mf = [(s.t >= a) & (s.t < b) for s in (e, h, f)]
        yield (midhmi.EmgStream(e.t[me], e.data[me], rate_hz=e.rate_hz),
               midhmi.ImuStream(h.t[mh], h.acc[mh], h.gyro[mh], h.quat[mh], rate_hz=h.rate_hz),
               midhmi.ImuStream(f.t[mf], quat=f.quat[mf], rate_hz=f.rate_hz))


def test_blocks_pushed_give_exactly_the_whole_decode(myo_sessions):
    r = midhmi.read_recording(myo_sessions[1])
    d = midhmi.Decoder(default_model(8))
    whole = d.decode(r)
    d.reset()
    parts = []
    for emg, hand, fore in blocks(r, 0.7):
        admissions = d.push(emg=emg, hand_imu=hand, forearm_imu=fore)
        assert sorted(admissions) == ["emg", "forearm_imu", "hand_imu"]
        assert len(admissions["emg"]) == len(emg.t) and not admissions["emg"].any()  # 0: accepted
        parts.append(d.poll_all())
    d.flush()
    parts.append(d.poll_all())
    for c in d.columns:
        assert np.array_equal(np.concatenate([p[c] for p in parts]), whole[c]), c


def test_poll_gives_the_outputs_one_by_one(myo_sessions):
    r = midhmi.read_recording(myo_sessions[2])
    d = midhmi.Decoder(default_model(8))
    whole = d.decode(r)
    d.reset()
    e, h, f = r.emg, r.hand_imu, r.forearm_imu
    d.push(emg=e, hand_imu=h, forearm_imu=f)
    d.flush()
    outs = []
    while (o := d.poll()) is not None:
        outs.append(o)
    assert [o.t for o in outs] == whole["t"].tolist()
    assert [o.gesture for o in outs] == whole["gesture"].tolist()
    np.testing.assert_array_equal([o.grip_force for o in outs], whole["grip_force"])
    np.testing.assert_array_equal(np.stack([o.hand_orientation for o in outs])[:, 0], whole["hand_qw"])
    first = outs[0]
    assert first.probabilities.dtype == np.float32 and first.probabilities.shape == (len(d.class_names),)
    assert abs(float(first.probabilities.sum()) - 1) < 1e-5
    assert first.flag_names == [] and first.valid


def test_pushes_report_admissions(myo_sessions):
    r = midhmi.read_recording(myo_sessions[0])
    d = midhmi.Decoder(default_model(8), max_abs_emg=1e3)
    e = r.emg
    x = e.data[:20].copy()
    x[4, 1] = 5e3  # beyond max_abs_emg
    a = d.push_emg(e.t[:20], x)
    assert a.dtype == np.uint8 and a.shape == (20,)
    assert [midhmi.ADMISSIONS[k] for k in a[3:6]] == ["accepted", "out_of_range", "accepted"]
    # Samples not after the stream's previous one.
    assert [midhmi.ADMISSIONS[k] for k in d.push_emg(e.t[10:12], e.data[10:12])] == ["out_of_order"] * 2
    h = r.hand_imu
    q = h.quat[:3].copy()
    q[1] *= 1.5  # not a unit quaternion
    assert [midhmi.ADMISSIONS[k] for k in d.push_hand_imu(h.t[:3], h.acc[:3], h.gyro[:3], q)] == [
        "accepted", "not_unit_quaternion", "accepted"]
    assert [midhmi.ADMISSIONS[k] for k in d.push_forearm_imu(h.t[:3], r.forearm_imu.quat[:3])] == ["accepted"] * 3
    s = d.stats
    assert (s["rejected_emg"], s["rejected_hand"], s["emg_samples"], s["hand_imu_samples"]) == (3, 1, 19, 2)


@pytest.mark.parametrize("call, message", [
    (lambda d, e: d.push_emg(e.t[:5], e.data[:5].astype(np.float64)), "Decoder.push_emg: x has dtype float64, expected float32"),
    (lambda d, e: d.push_emg(e.t[:5], e.data[:5, :3]), "Decoder.push_emg: x has shape (5, 3), expected (N, 8)"),
    (lambda d, e: d.push_emg(e.t[:5], e.data[:4]), "Decoder.push_emg: x has 4 rows, t has 5"),
    (lambda d, e: d.push_emg(e.t[:5].astype(np.float32), e.data[:5]), "Decoder.push_emg: t has dtype float32, expected float64"),
    (lambda d, e: d.push_emg(np.r_[e.t[:3], e.t[2:4]], e.data[:5]), "Decoder.push_emg: t[3] = 0.01 does not increase (t[2] = 0.01)"),
    (lambda d, e: d.push_emg(e.t[:5], np.where(np.arange(40).reshape(5, 8) == 17, np.nan, e.data[:5]).astype(np.float32)),
     "Decoder.push_emg: x[2, 1] is nan"),
    (lambda d, e: d.push_hand_imu(e.t[:5], np.zeros((5, 3)), np.zeros((5, 2))), "Decoder.push_hand_imu: gyro has shape (5, 2), expected (N, 3)"),
    (lambda d, e: d.push_forearm_imu(e.t[:2], [[1.0, 0, 0, 0], [np.inf, 0, 0, 0]]), "Decoder.push_forearm_imu: quat[1, 0] is infinite"),
    (lambda d, e: d.push_emg("0.1", e.data[:1]), "Decoder.push_emg: t has dtype <U3, expected float64"),
    (lambda d, e: d.set_robot_pose([0.0, 0.0], [1.0, 0, 0, 0]), "Decoder.set_robot_pose: position has shape (2,), expected (3,)"),
])
def test_bad_arrays_raise_naming_the_argument(myo_sessions, call, message):
    d = midhmi.Decoder(default_model(8))
    e = midhmi.read_recording(myo_sessions[0]).emg
    with pytest.raises(midhmi.InputError) as err:
        call(d, e)
    assert str(err.value) == message
    assert d.stats["emg_samples"] == 0  # nothing of a refused block was pushed


def test_options_are_the_decoder_options(myo_sessions, tmp_path):
    model = default_model(8)
    assert midhmi.DECODER_OPTIONS["debounce_windows"] == 3 and midhmi.DECODER_OPTIONS["pose_detector"] is None
    assert midhmi.DECODER_OPTIONS["gesture_policy"] == "evidence" and midhmi.DECODER_OPTIONS["evidence_margin"] == 4.0
    with pytest.raises(midhmi.ConfigError, match="unknown option 'debounce' \\(known: gesture_policy, debounce_windows, "):
        midhmi.Decoder(model, debounce=5)
    with pytest.raises(midhmi.ConfigError, match="unknown gesture policy 'vote' \\(expected debounce or evidence\\)"):
        midhmi.Decoder(model, gesture_policy="vote")
    with pytest.raises(midhmi.ConfigError, match="unknown position estimator 'kalman' \\(expected soft-zupt, naive or ekf\\)"):
        midhmi.Decoder(model, pose_estimator="kalman")
    with pytest.raises(midhmi.ConfigError, match="DecoderOptions::evidence_margin is -1: 0 \\(none\\) or more nats"):
        midhmi.Decoder(model, evidence_margin=-1.0)
    with pytest.raises(midhmi.ConfigError, match="option 'debounce_windows' is a str, expected int"):
        midhmi.Decoder(model, debounce_windows="3")
    with pytest.raises(midhmi.InputError, match="nothere.safetensors"):
        midhmi.Decoder(tmp_path / "nothere.safetensors")
    # Options change what is decoded as they change `midhmi decode`'s.
    recording = myo_sessions[3]
    run_cli("decode", "--model", model, "--recording", recording, "--out", tmp_path / "cli.csv", "--debounce", 6,
            "--force-policy", "continuous", "--gesture-policy", "debounce", "--q-offset", "0.7071067811865476,0,0,0.7071067811865476")
    d = midhmi.Decoder.from_file(model, debounce_windows=6, force_policy="continuous", gesture_policy="debounce",
                                 q_offset=[1.0, 0, 0, 1.0])
    # The default estimator is the EKF: its last bits may differ, as above.
    assert_equals_cli_csv(d.decode(recording), d.columns, tmp_path / "cli.csv", rtol=1e-9)


def test_the_decoder_describes_its_model():
    d = midhmi.Decoder(default_model(8))
    meta = d.metadata
    assert meta == midhmi.model_metadata(default_model(8))
    window = meta["window"]
    assert (d.emg_channels, d.emg_rate_hz, d.window_length, d.window_step) == (8, window["rate_hz"], window["length"], window["step"])
    assert d.window_step_s == window["step"] / window["rate_hz"]
    assert meta["networks"]["adf"]["classes"] == d.class_names
    assert meta["networks"]["adf"]["emg_channels"] == 8
