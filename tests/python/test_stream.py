"""midhmi.torch.stream: the windows of recordings read one at a time, sharded
over processes and DataLoader workers. Over the readers of an epoch every
window of every recording arrives exactly once, as TrainingSet cuts it; the
summary's range and counts are those of the recordings taken together; the
order is the seed's and the epoch's."""

import numpy as np
import pytest

import midhmi

pytestmark = pytest.mark.ddp


@pytest.fixture(scope="module")
def torch():
    return pytest.importorskip("torch")


@pytest.fixture(scope="module")
def summary(torch, myo_sessions):
    from midhmi.torch import stream
    return stream.summarise(myo_sessions[:4], sequence=4)


def keys(items):
    return [(int(b["recording"]), int(b["first"])) for b in items]


def test_every_window_arrives_once_over_the_readers(torch, myo_sessions, summary):
    from midhmi.torch.stream import RecordingStream
    paths = myo_sessions[:4]
    seen = []
    for rank in (0, 1):
        for item in RecordingStream(paths, summary, shuffle_buffer=50, seed=3, rank=rank, world_size=2):
            seen.append(item)
    assert sorted(keys(seen)) == sorted({k for k in keys(seen)})  # none twice
    assert len(seen) == sum(summary["windows"])
    # Each as TrainingSet cuts it from its recording, nothing held out.
    for i, path in enumerate(paths):
        w = midhmi.TrainingSet(train=[path], validation_tail=0).windows("train")
        at = {int(f): k for k, f in enumerate(w["first"])}
        mine = [b for b in seen if int(b["recording"]) == i]
        assert len(mine) == len(w["first"]) == summary["windows"][i]
        for b in mine[::7]:
            k = at[int(b["first"])]
            assert np.array_equal(b["emg"].numpy(), w["emg"][k]) and np.array_equal(b["quat"].numpy(), w["quat"][k])
            assert int(b["gesture"]) == w["gesture"][k] and float(b["force"]) == np.float32(w["force"][k])


def test_the_summary_is_the_recordings_taken_together(torch, myo_sessions, summary):
    together = midhmi.TrainingSet(train=myo_sessions[:4], validation=[myo_sessions[4]])
    np.testing.assert_array_equal(summary["emg_min"], together.emg_min)
    np.testing.assert_array_equal(summary["emg_max"], together.emg_max)
    w = together.windows("train")
    assert list(summary["class_counts"]) == list(np.bincount(w["gesture"], minlength=len(together.classes)))
    assert summary["classes"] == together.classes and summary["channels"] == 8
    for g in range(1, len(together.classes)):
        seqs = together.sequences("train", g, 4)
        assert sum(c[g] for c in summary["sequences"]) == len(seqs)
        f = w["force"][seqs]
        assert summary["force"][g]["count"] == f.size
        assert summary["force"][g]["mean"] == pytest.approx(f.mean(), rel=1e-12)
        assert summary["force"][g]["sd"] == pytest.approx(f.std(), rel=1e-9)


def test_the_order_is_the_seed_s_and_the_epoch_s(torch, myo_sessions, summary):
    from midhmi.torch.stream import RecordingStream
    s = RecordingStream(myo_sessions[:4], summary, shuffle_buffer=64, seed=3, rank=0, world_size=1)
    first = keys(s)
    assert keys(s) == first  # the same again
    s.set_epoch(1)
    again = keys(s)
    assert again != first and sorted(again) == sorted(first)
    unshuffled = keys(RecordingStream(myo_sessions[:4], summary, shuffle_buffer=0, seed=3, rank=0, world_size=1))
    assert unshuffled != first and sorted(unshuffled) == sorted(first)
    # Without a buffer: recording by recording in the epoch's order, each in time.
    firsts = [f for _, f in unshuffled[:summary["windows"][unshuffled[0][0]]]]
    assert firsts == sorted(firsts)


def test_workers_split_a_rank_s_share_and_steps_fit_every_rank(torch, myo_sessions, summary):
    from torch.utils.data import DataLoader
    from midhmi.torch.stream import RecordingStream
    s = RecordingStream(myo_sessions[:4], summary, shuffle_buffer=16, seed=2, rank=1, world_size=2)
    batches = list(DataLoader(s, batch_size=8, num_workers=2))
    got = sorted((int(r), int(f)) for b in batches for r, f in zip(b["recording"], b["first"]))
    share = s.share(1)
    assert sorted(s.share(1, 0, 2) + s.share(1, 1, 2)) == sorted(share)  # the workers split the rank's share
    assert {r for r, _ in got} == set(share)
    assert len(got) == sum(summary["windows"][i] for i in share)
    assert all(b["emg"].shape[1:] == (8, summary["window_length"]) for b in batches)
    per_rank = [sum(summary["windows"][i] for i in s.share(r)) // 8 for r in (0, 1)]
    assert s.steps(8) == min(per_rank)


def test_a_gesture_s_sequences(torch, myo_sessions, summary):
    from midhmi.torch.stream import RecordingStream
    s = RecordingStream(myo_sessions[:4], summary, gesture=2, shuffle_buffer=0, rank=0, world_size=1)
    items = list(s)
    assert len(items) == sum(c[2] for c in summary["sequences"]) > 0
    for b in items:
        assert b["emg"].shape == (4, 8, summary["window_length"]) and b["force"].shape == (4,)
        assert int(b["gesture"]) == 2 and np.all(np.diff(b["first"].numpy()) > 0)


def test_bad_input_is_an_error_naming_it(torch, myo_sessions, summary):
    from midhmi.torch.stream import RecordingStream
    with pytest.raises(ValueError, match="the summary is of 4 recordings, 2 given"):
        RecordingStream(myo_sessions[:2], summary)
    with pytest.raises(ValueError, match="shuffle_buffer must be >= 0"):
        RecordingStream(myo_sessions[:4], summary, shuffle_buffer=-1)
    # Options that cut other windows than the summary counted.
    with pytest.raises(ValueError, match="give summarise\\(\\) and the stream the same options"):
        next(iter(RecordingStream(myo_sessions[:4], summary, window=0.2, step=0.1)))


def test_a_streamed_job_needs_a_recording_for_every_reader(torch, myo_sessions):
    from midhmi.torch.ddp import train_ddp
    with pytest.raises(ValueError, match="1 training recordings for 1 processes x 2 workers"):
        train_ddp(train=myo_sessions[:1], stream=True, workers=2, epochs=1, log=None)
    with pytest.raises(ValueError, match="give train= and validation="):
        train_ddp(data=myo_sessions, stream=True, epochs=1, log=None)
