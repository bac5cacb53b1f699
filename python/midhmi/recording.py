"""Recordings as NumPy arrays: the streams of ``midhmi::io::Recording``
(docs/recording-format.md) with the C++ member names.

Samples are rows; time in seconds (float64, one clock for the session); sEMG
float32 in microvolts; accelerations (m/s^2), angular rates (rad/s),
positions (m) and forces (N) float64; quaternions float64 ``(w, x, y, z)``.
The classes only hold the arrays: they are checked (dtype, shape, finite
values, increasing time, label ranges) by the C++ validation, with its
messages, whenever a recording goes to the library (``write_recording``,
``Decoder.decode``, ``train``, ...).

    r = midhmi.read_recording("S01_session1.h5")
    r.emg.t, r.emg.data             # [N], [N, C]
    r.hand_imu.quat                 # [M, 4] or None
    midhmi.write_recording("copy.h5", r)
"""

import numpy as np

__all__ = ["EmgStream", "ImuStream", "ForceStream", "MocapStream",
           "LabelStream", "TruthStream", "Recording"]

def _array(value):
    return None if value is None else np.asarray(value)


def _shape(a):
    return "None" if a is None else "x".join(str(n) for n in a.shape) + " " + str(a.dtype)


class EmgStream:
    """The armband's sEMG: ``t`` float64 [N] (s), ``data`` float32 [N, C] (uV)."""

    def __init__(self, t, data, rate_hz=2000.0, layout="", pitch_mm=0.0):
        self.t = _array(t)
        self.data = _array(data)
        self.rate_hz = float(rate_hz)
        self.layout = str(layout)      # electrode grid "rows x columns", e.g. "4x16"; "" unknown
        self.pitch_mm = float(pitch_mm)  # 0: unknown

    @property
    def channels(self):
        return int(self.data.shape[1])

    def __len__(self):
        return len(self.t)

    def __repr__(self):
        return "EmgStream(%d samples x %d channels at %g Hz)" % (len(self.t), self.channels, self.rate_hz)


class ImuStream:
    """One IMU: ``t`` [N]; ``acc`` [N, 3] (m/s^2, body frame, gravity as
    ``gravity`` says), ``gyro`` [N, 3] (rad/s), ``quat`` [N, 4]
    (imuworld_q_body, w x y z); a part the device does not give is None."""

    def __init__(self, t, acc=None, gyro=None, quat=None, rate_hz=400.0, gravity="included"):
        self.t = _array(t)
        self.acc = _array(acc)
        self.gyro = _array(gyro)
        self.quat = _array(quat)
        self.rate_hz = float(rate_hz)
        self.gravity = str(gravity)  # "included" (specific force) or "removed"

    def __len__(self):
        return len(self.t)

    def __repr__(self):
        return "ImuStream(%d samples at %g Hz; acc %s, gyro %s, quat %s; gravity %s)" % (
            len(self.t), self.rate_hz, _shape(self.acc), _shape(self.gyro), _shape(self.quat), self.gravity)


class ForceStream:
    """Grasp force: ``t`` [N] (s), ``value`` [N] (N)."""

    def __init__(self, t, value, rate_hz=10.0):
        self.t = _array(t)
        self.value = _array(value)
        self.rate_hz = float(rate_hz)

    def __len__(self):
        return len(self.t)

    def __repr__(self):
        return "ForceStream(%d samples at %g Hz)" % (len(self.t), self.rate_hz)


class MocapStream:
    """Motion capture of the hand: ``t`` [N], ``position`` [N, 3]
    (world_p_hand, m), ``quat`` [N, 4] (world_q_hand, w x y z)."""

    def __init__(self, t, position, quat, rate_hz=100.0):
        self.t = _array(t)
        self.position = _array(position)
        self.quat = _array(quat)
        self.rate_hz = float(rate_hz)

    def __len__(self):
        return len(self.t)

    def __repr__(self):
        return "MocapStream(%d samples at %g Hz)" % (len(self.t), self.rate_hz)


class LabelStream:
    """Gesture labels as intervals [t_start, t_end) (float64 [M]) with
    ``gesture`` int32 [M], indices into ``names``."""

    def __init__(self, t_start, t_end, gesture, names):
        self.t_start = _array(t_start)
        self.t_end = _array(t_end)
        self.gesture = _array(gesture)
        self.names = [str(n) for n in names]

    def __len__(self):
        return len(self.gesture)

    def __repr__(self):
        return "LabelStream(%d intervals of %s)" % (len(self.gesture), ", ".join(self.names))


class TruthStream:
    """Ground truth of simulated sessions: named series ``series[name]``
    float64 [N, k] on the timestamps ``t`` [N], and named constants
    ``constants[name]`` float64 [n] (e.g. ``q_offset``)."""

    def __init__(self, t, series=None, constants=None):
        self.t = _array(t)
        self.series = {str(k): _array(v) for k, v in (series or {}).items()}
        self.constants = {str(k): _array(v) for k, v in (constants or {}).items()}

    def __len__(self):
        return len(self.t)

    def __repr__(self):
        return "TruthStream(%d samples; series %s; constants %s)" % (
            len(self.t), ", ".join(self.series) or "none", ", ".join(self.constants) or "none")


def _renamed(old, new):
    import warnings
    warnings.warn("Recording.%s is now Recording.%s" % (old, new), DeprecationWarning, stacklevel=3)


class Recording:
    """A session: the description and every stream present (None when absent)."""

    def __init__(self, subject="", session="", device="", notes="", emg=None, hand_imu=None,
                 forearm_imu=None, force=None, mocap=None, labels=None, truth=None):
        self.subject = str(subject)
        self.session = str(session)
        self.device = str(device)
        self.notes = str(notes)
        self.emg = emg
        self.hand_imu = hand_imu
        self.forearm_imu = forearm_imu
        self.force = force
        self.mocap = mocap
        self.labels = labels
        self.truth = truth

    # The names before every part of midhmi called the IMUs one way; they
    # still work, with a DeprecationWarning, and go in a later release.
    @property
    def imu_hand(self):
        _renamed("imu_hand", "hand_imu")
        return self.hand_imu

    @imu_hand.setter
    def imu_hand(self, value):
        _renamed("imu_hand", "hand_imu")
        self.hand_imu = value

    @property
    def imu_forearm(self):
        _renamed("imu_forearm", "forearm_imu")
        return self.forearm_imu

    @imu_forearm.setter
    def imu_forearm(self, value):
        _renamed("imu_forearm", "forearm_imu")
        self.forearm_imu = value

    def streams(self):
        """The names of the streams present, in file order (io::streams_in)."""
        from ._midhmi import streams_in
        return streams_in(self)

    def __repr__(self):
        who = "/".join(x for x in (self.subject, self.session) if x) or "unnamed"
        return "Recording(%s: %s)" % (who, ", ".join(self.streams()) or "no streams")
