"""From a recording to plots with the Python package midhmi (docs/python.md):
decode it with the Decoder (as `midhmi decode` does), score the gestures
against the recording's labels, calibrate q_offset from its IMU and motion
capture, run the classical baseline (Hudgins' features and LDA, LibEMG's
names), and plot the decode with matplotlib where it is installed.

    build/midhmi simulate --out /tmp/sim --subjects 1 --sessions 1 --grasp-s 4 --quiet
    PYTHONPATH=build/python /usr/bin/python3 examples/python/decode_and_plot.py /tmp/sim/S01_session1.h5 --out /tmp/plots
"""

import argparse
import os
import sys

import numpy as np

import midhmi


def label_at(labels, t):
    """The label index at each time (-1 outside every interval)."""
    out = np.full(len(t), -1)
    for a, b, g in zip(labels.t_start, labels.t_end, labels.gesture):
        out[(t >= a) & (t < b)] = g
    return out


def sliding_windows(data, length, step):
    """[N, C] samples -> [n, C, T] windows (LibEMG's get_windows layout)."""
    starts = np.arange(0, len(data) - length + 1, step)
    return np.stack([data[s:s + length].T for s in starts]), starts


def plot(r, d, out, folder):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plots (sudo apt-get install python3-matplotlib)")
        return
    os.makedirs(folder, exist_ok=True)
    t = out["t"]
    fig, ax = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
    truth = label_at(r.labels, t)
    ax[0].step(t, truth, where="post", label="label", color="0.6", lw=3)
    ax[0].step(t, out["gesture"], where="post", label="decoded (debounced)", color="C0")
    ax[0].set_yticks(range(len(d.class_names)), d.class_names)
    ax[0].legend(loc="upper right")
    probabilities = np.stack([out["p_" + c] for c in d.class_names])
    ax[1].imshow(probabilities, aspect="auto", origin="lower", extent=(t[0], t[-1], -0.5, len(d.class_names) - 0.5),
                 interpolation="nearest", cmap="viridis")
    ax[1].set_yticks(range(len(d.class_names)), d.class_names)
    ax[1].set_ylabel("ADF-Net")
    if r.force is not None:
        ax[2].plot(r.force.t, r.force.value, color="0.6", lw=3, label="force sensor")
    ax[2].plot(t, out["grip_force"], color="C1", label="grip command")
    ax[2].set_ylabel("N")
    ax[2].set_xlabel("s")
    ax[2].legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "decode.png"), dpi=100)
    fig, ax = plt.subplots(figsize=(6, 6))
    # Both from where the hand started: the IMUs integrate from zero.
    if r.mocap is not None:
        start = r.mocap.position[np.searchsorted(r.mocap.t, t[0])]
        ax.plot(r.mocap.position[:, 0] - start[0], r.mocap.position[:, 1] - start[1], color="0.6", lw=3, label="motion capture")
    ax.plot(out["hand_px"] - out["hand_px"][0], out["hand_py"] - out["hand_py"][0], color="C2", label="decoded (ZUPT-EKF)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend()
    fig.savefig(os.path.join(folder, "trajectory.png"), dpi=100)
    print("plots: %s, %s" % (os.path.join(folder, "decode.png"), os.path.join(folder, "trajectory.png")))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("recording", help="a recording file (midhmi simulate writes some)")
    p.add_argument("--model", help="a model file (default: the shipped default model for the recording's channels)")
    p.add_argument("--out", default="python-plots", help="folder for the plots")
    a = p.parse_args()

    r = midhmi.read_recording(a.recording)
    print(r)
    print("  ", r.emg)

    # 1. This session's q_offset from the hand IMU's orientation and the motion capture.
    options = {"pose_estimator": "ekf"}
    if r.hand_imu is not None and r.hand_imu.quat is not None and r.mocap is not None:
        c = midhmi.calibrate(r.hand_imu.t, r.hand_imu.quat, r.mocap.t, r.mocap.quat)
        print("q_offset %s, 1-sigma %s deg, residual %.2f deg rms" % (np.round(c["q_offset"], 4), np.round(c["sigma_deg"], 4),
                                                                       c["rms_deg"]))
        options["q_offset"] = c["q_offset"]

    # 2. Decode as `midhmi decode` does, with that q_offset: one row per window step, the CSV's columns as arrays.
    d = midhmi.Decoder(a.model or midhmi.default_model_for(r.emg.channels), **options)
    out = d.decode(r)
    print("decoded %d windows (%d valid); columns %s ... %s" % (len(out["t"]), out["valid"].sum(), d.columns[:6], d.columns[-4:]))
    if r.labels is not None:
        # Score each window by the label at its centre.
        centre = out["t"] - 0.5 * d.window_length / d.emg_rate_hz
        truth = label_at(r.labels, centre)
        names = [r.labels.names[k] for k in truth[truth >= 0]]
        decoded = [d.class_names[int(k)] for k in out["predicted"][truth >= 0]]
        print("gesture CA (arg-max per window): %.1f %%" % (100 * np.mean(np.array(names) == np.array(decoded))))

    # 3. The classical baseline on the raw sEMG: HTD features (LibEMG's names and layout), LDA, first half vs second half.
    if r.labels is not None:
        length, step = d.window_length, d.window_step
        windows, starts = sliding_windows(r.emg.data, length, step)
        y = label_at(r.labels, r.emg.t[starts + length // 2])
        keep = y >= 0
        windows, y = windows[keep], y[keep]
        noise = np.median(np.abs(np.diff(r.emg.data, axis=0)))  # a threshold from the signal's own scale
        fe = midhmi.FeatureExtractor("HTD", zc_threshold=float(noise), ssc_threshold=float(noise) ** 2)
        X = fe.extract(windows)
        half = len(X) // 2
        lda = midhmi.StandardisedClassifier(midhmi.LdaClassifier())
        lda.fit(X[:half], y[:half], n_classes=len(r.labels.names))
        print("HTD + LDA, trained on the first half, CA on the second: %.1f %% (%d features per window)" % (
            100 * midhmi.classification_accuracy(y[half:], lda.predict(X[half:])), X.shape[1]))

    plot(r, d, out, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
