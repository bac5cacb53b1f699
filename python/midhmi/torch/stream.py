"""The training windows of midhmi recordings as a stream, for PyTorch
training on more data than one machine's memory holds (docs/training.md,
"Distributed training").

    summary = summarise(paths, window=0.075, step=0.0375)
    windows = RecordingStream(paths, summary, shuffle_buffer=4096, seed=1)
    for epoch in range(epochs):
        windows.set_epoch(epoch)
        for batch in DataLoader(windows, batch_size=32, drop_last=True):
            batch["emg"], batch["quat"], batch["gesture"], batch["force"]

Each recording is read whole, one at a time, through ``midhmi.TrainingSet``
(the library's alignment, filters and windows: the windows ``midhmi train``
cuts and the Decoder sees, every one of them, with nothing held out), and its
windows pass a shuffle buffer of ``shuffle_buffer`` items; what a process
holds is one recording and the buffer, whatever the number of people.

Sharding: every epoch the recordings are put in one order drawn from
(seed, epoch), the same in every process; rank r of a world of n takes
every n-th from the r-th, and its DataLoader's worker w of m every m-th of
those from the w-th (so a rank's recordings do not depend on its worker
count). Over the readers of an epoch every window is read exactly once. The
readers hold different numbers of windows; ``steps()`` is the number of
full batches the smallest share gives, which every process of a
DistributedDataParallel job then takes (the rest of each share waits for a
later epoch's order).

``summarise()`` reads every recording once for what the training needs
before its first step: the normalisation range (min-max over the training
recordings, as ``midhmi train``), the windows per class (class weights), the
windows and MCF-Net sequences of each recording (``steps()``), and the force
statistics of each gesture's sequences.
"""

import numpy as np
import torch
from torch.utils.data import IterableDataset, get_worker_info

__all__ = ["summarise", "summarise_one", "merge", "RecordingStream", "reader_share", "epoch_order"]


def _training_set(path, options):
    import midhmi  # the extension: the C++ windows

    # validation_tail=0: a recording of the stream keeps every window.
    return midhmi.TrainingSet(train=[path], validation_tail=0, **options)


def epoch_order(n, seed, epoch):
    """The order of the n recordings in an epoch: the same in every process."""
    return np.random.default_rng([seed, epoch]).permutation(n)


def reader_share(order, reader, readers):
    """The recordings (indices, in order) that reader `reader` of `readers` takes."""
    return [int(i) for i in order[reader::readers]]


def _world(rank, world_size):
    if rank is not None:
        return rank, world_size if world_size is not None else 1
    if torch.distributed.is_available() and torch.distributed.is_initialized():
        return torch.distributed.get_rank(), torch.distributed.get_world_size()
    return 0, 1


def summarise_one(path, sequence=8, **options):
    """What summarise() needs of one recording (read once): its classes,
    channels, window length, range, windows per class, sequences per class
    and their force sums."""
    s = _training_set(path, options)
    w = s.windows("train")
    classes = len(s.classes)
    force = np.zeros((classes, 3))  # per class: count, sum, sum of squares of the sequences' window forces
    sequences = []
    for g in range(classes):
        seqs = s.sequences("train", g, sequence)
        sequences.append(len(seqs))
        f = w["force"][seqs]
        force[g] = (f.size, f.sum(), (f * f).sum())
    return {"path": str(path), "classes": list(s.classes), "channels": s.channels, "window_length": s.window_length,
            "emg_min": s.emg_min.copy(), "emg_max": s.emg_max.copy(),
            "class_counts": np.bincount(w["gesture"], minlength=classes).astype(np.int64), "windows": len(w["gesture"]),
            "sequences": sequences, "force": force, "with_force": bool(s.with_force), "metadata": s.metadata(),
            "options": dict(s.options), "sequence": sequence}


def merge(parts):
    """summarise() of the recordings whose summarise_one() these are, in order."""
    if not parts:
        raise ValueError("summarise: no recordings")
    first = parts[0]
    for p in parts[1:]:
        if (p["classes"], p["channels"], p["window_length"]) != (first["classes"], first["channels"], first["window_length"]):
            raise ValueError("summarise: %s has classes %s, %d channels, windows of %d samples; %s has %s, %d, %d"
                             % (p["path"], p["classes"], p["channels"], p["window_length"], first["path"], first["classes"],
                                first["channels"], first["window_length"]))
    n, total, squares = np.sum([p["force"] for p in parts], axis=0).T
    mean = np.divide(total, n, out=np.zeros_like(total), where=n > 0)
    var = np.divide(squares, n, out=np.zeros_like(total), where=n > 0) - mean * mean
    return {"classes": first["classes"], "channels": first["channels"], "window_length": first["window_length"],
            "emg_min": np.min([p["emg_min"] for p in parts], axis=0), "emg_max": np.max([p["emg_max"] for p in parts], axis=0),
            "class_counts": np.sum([p["class_counts"] for p in parts], axis=0), "windows": [p["windows"] for p in parts],
            "sequences": [p["sequences"] for p in parts], "with_force": all(p["with_force"] for p in parts),
            "force": [{"count": int(c), "mean": float(m), "sd": float(np.sqrt(max(v, 0.0)))} for c, m, v in zip(n, mean, var)],
            "metadata": first["metadata"], "options": first["options"], "sequence": first["sequence"]}


def summarise(recordings, sequence=8, **options):
    """One pass over the recordings (paths): a dict with `classes`,
    `channels`, `window_length`, `emg_min` and `emg_max` (float32 arrays: the
    range over all of them, as ``midhmi train``'s min-max range of its
    training split), `class_counts`, `windows` (per recording), `sequences`
    (per recording, per class: runs of `sequence` windows), `force` (per
    class: count, mean and population sd of the sequences' window forces, as
    the sequences see them), `with_force`, `metadata` (what goes with the
    windows into a model file) and `options` (TrainingSet's, resolved).
    `options` are midhmi.TrainingSet's. A job of several processes gives each
    a share to summarise_one() and merges the parts (midhmi.torch.ddp)."""
    return merge([summarise_one(p, sequence, **options) for p in recordings])


class RecordingStream(IterableDataset):
    """The windows (or, with `gesture`, MCF-Net's sequences of that class)
    of recordings, read one recording at a time, sharded over the processes
    of torch.distributed and the DataLoader's workers, shuffled through a
    buffer. Items are dicts of tensors: `emg` float32 [C, T] (filtered, not
    normalised), `quat` [4, T], `gesture` int64, `force` float32,
    `recording` (its index in `recordings`) and `first` (the window's first
    sEMG sample in it); a sequence has [L, C, T], [L, 4, T], [L] and `first` [L]."""

    def __init__(self, recordings, summary, *, gesture=None, shuffle_buffer=4096, seed=1, rank=None, world_size=None,
                 **options):
        if shuffle_buffer < 0:
            raise ValueError("RecordingStream: shuffle_buffer must be >= 0, got %d" % shuffle_buffer)
        if len(summary["windows"]) != len(recordings):
            raise ValueError("RecordingStream: the summary is of %d recordings, %d given" % (len(summary["windows"]), len(recordings)))
        self.recordings = list(recordings)
        self.summary = summary
        self.gesture = gesture
        self.shuffle_buffer = shuffle_buffer
        self.seed = seed
        self.rank, self.world_size = _world(rank, world_size)
        self.options = dict(options)
        if not summary["with_force"]:
            self.options["no_force"] = True
        self.epoch = 0

    def set_epoch(self, epoch):
        """The epoch whose order the next iteration takes (as DistributedSampler.set_epoch)."""
        self.epoch = epoch

    def _items_of(self, i):
        return self.summary["windows"][i] if self.gesture is None else self.summary["sequences"][i][self.gesture]

    def share(self, rank, worker=0, workers=1):
        """The recordings (indices) that worker `worker` of `workers` of process `rank` takes this epoch."""
        order = epoch_order(len(self.recordings), self.seed, self.epoch)
        return reader_share(reader_share(order, rank, self.world_size), worker, workers)

    def steps(self, batch, workers=1):
        """Full batches of `batch` items that every process can take this epoch:
        the smallest process's share (each DataLoader worker batches its own items)."""
        return min(sum(sum(self._items_of(i) for i in self.share(r, w, workers)) // batch for w in range(workers))
                   for r in range(self.world_size))

    def _read(self, i):
        s = _training_set(self.recordings[i], self.options)
        w = s.windows("train")
        if len(w["gesture"]) != self.summary["windows"][i]:
            raise ValueError("RecordingStream: %s gives %d windows, its summary %d: give summarise() and the stream the same options"
                             % (self.recordings[i], len(w["gesture"]), self.summary["windows"][i]))
        recording = torch.tensor(i)
        if self.gesture is None:
            for k in range(len(w["gesture"])):
                yield {"emg": torch.from_numpy(w["emg"][k].copy()), "quat": torch.from_numpy(w["quat"][k].copy()),
                       "gesture": torch.tensor(int(w["gesture"][k])), "force": torch.tensor(float(w["force"][k]), dtype=torch.float32),
                       "recording": recording, "first": torch.tensor(int(w["first"][k]))}
        else:
            for seq in s.sequences("train", self.gesture, self.summary["sequence"]):
                yield {"emg": torch.from_numpy(w["emg"][seq]), "quat": torch.from_numpy(w["quat"][seq]),
                       "gesture": torch.tensor(self.gesture), "force": torch.from_numpy(w["force"][seq].astype(np.float32)),
                       "recording": recording, "first": torch.from_numpy(w["first"][seq])}

    def __iter__(self):
        info = get_worker_info()
        worker, workers = (info.id, info.num_workers) if info is not None else (0, 1)
        rng = np.random.default_rng([self.seed, self.epoch, self.rank, worker])
        buffer = []
        for i in self.share(self.rank, worker, workers):
            for item in self._read(i):
                if len(buffer) < self.shuffle_buffer:
                    buffer.append(item)
                    continue
                j = int(rng.integers(len(buffer) + 1))
                if j == len(buffer):  # the new item itself (reservoir-style, so no item is held back longer than it must)
                    yield item
                else:
                    yield buffer[j]
                    buffer[j] = item
        for j in rng.permutation(len(buffer)):
            yield buffer[int(j)]
