"""PyTorch's distributed training (DistributedDataParallel) of the contract's
networks on midhmi recordings, for when pre-training across many people
outgrows one machine (docs/training.md, "Distributed training").

    torchrun --nproc_per_node 4 -m midhmi.torch.ddp \\
        --train s1.h5,s2.h5,s3.h5 --val s4.h5 --out model.safetensors

Every process reads the recordings through ``midhmi.TrainingSet``: the C++
library's alignment, filters, windows and normalisation range, so the
windows are the ones ``midhmi train`` and the Decoder see. Every process
holds every window, or, with ``--stream``, reads the recordings one at a
time, its share of them (``midhmi.torch.stream``), and holds one recording
and a shuffle buffer. ADF-Net (the
gesture) and one MCF-Net per grasp gesture (the force) are trained with
PyTorch's own engine: the training windows are sharded over the processes
each epoch (``DistributedSampler``), the gradients averaged by DDP, Adam on a
cosine schedule with gradient clipping, model selection on the validation
split (validation CA for ADF-Net, R^2 for MCF-Net), as ``midhmi train``
defines them. The stationarity MLP is not trained here (``midhmi train``
trains it in seconds; without it the Decoder's pose uses SHOE). Rank 0 writes
one model file that the Decoder loads and ``load_model`` loads strictly.

One process without ``torchrun`` trains on its own (world size 1). The
backend is NCCL on GPUs and gloo on CPUs unless ``--backend`` says.
"""

import argparse
import copy
import hashlib
import json
import math
import os
import sys
import time

import numpy as np
import torch
import torch.distributed as dist
import torch.nn.functional as F
from torch.nn.parallel import DistributedDataParallel
from torch.utils.data import DataLoader
from torch.utils.data.distributed import DistributedSampler

from .adfnet import AdfNet
from .mcfnet import McfNet
from .model_file import save_model

__all__ = ["train_ddp", "state_digest", "main"]

# `midhmi train` trains no force network for the rest class.
REST_NAMES = ("re", "rest", "neutral")


class _World:
    """This process in the job: rank, size, device (from torchrun's environment)."""

    def __init__(self, backend=None, device=None):
        self.size = int(os.environ.get("WORLD_SIZE", "1"))
        self.rank = int(os.environ.get("RANK", "0"))
        local = int(os.environ.get("LOCAL_RANK", "0"))
        if device is None:
            device = "cuda:%d" % local if torch.cuda.is_available() else "cpu"
        self.device = torch.device(device)
        if self.device.type == "cuda":
            torch.cuda.set_device(self.device)
        self.owns_group = False
        if self.size > 1 and not dist.is_initialized():
            dist.init_process_group(backend or ("nccl" if self.device.type == "cuda" else "gloo"))
            self.owns_group = True
        self.distributed = self.size > 1

    def wrap(self, net):
        if not self.distributed:
            return net
        ids = [self.device.index] if self.device.type == "cuda" else None
        return DistributedDataParallel(net, device_ids=ids)

    def sum(self, values):
        """Sums a list of floats over the processes."""
        t = torch.tensor(values, dtype=torch.float64, device=self.device)
        if self.distributed:
            dist.all_reduce(t)
        return t.tolist()

    def my_part(self, n):
        """The contiguous share of n items this process evaluates."""
        return np.array_split(np.arange(n), self.size)[self.rank]

    def sync_buffers(self, net):
        # BatchNorm's running statistics move with each process's own batches:
        # rank 0's are everyone's, as DDP broadcasts them before each forward.
        if self.distributed:
            for b in net.buffers():
                dist.broadcast(b, 0)


def _cosine(lr, min_lr, epoch, epochs):
    """`midhmi train`'s schedule (train/optimizer.hpp, Schedule::cosine)."""
    return min_lr + (lr - min_lr) * 0.5 * (1.0 + math.cos(math.pi * min(epoch, epochs) / epochs))


def _batches(world, n, batch, epoch, seed):
    """This process's mini-batches of one epoch: PyTorch's DistributedSampler
    (shuffled by seed and epoch, padded so that every process takes as many
    steps), cut into batches of `batch`."""
    sampler = DistributedSampler(range(n), num_replicas=world.size, rank=world.rank, shuffle=True, seed=seed)
    sampler.set_epoch(epoch)
    order = list(sampler)
    return [order[b:b + batch] for b in range(0, len(order), batch)]


def _class_weights(y, classes):
    """Inverse frequency, normalised to mean 1 over the classes present (as `midhmi train`)."""
    counts = np.bincount(y, minlength=classes).astype(np.float64)
    w = np.zeros(classes)
    present = counts > 0
    w[present] = len(y) / counts[present]
    w *= present.sum() / w.sum()
    return w


def state_digest(networks):
    """SHA-256 of every network's state (parameters and buffers), in order."""
    h = hashlib.sha256()
    for prefix, net in networks.items():
        for name, t in net.state_dict().items():
            h.update((prefix + "." + name).encode())
            h.update(t.detach().cpu().contiguous().numpy().tobytes())
    return h.hexdigest()


class _Split:
    """The windows of one split on the device."""

    def __init__(self, windows, device):
        self.emg = torch.from_numpy(windows["emg"]).to(device)
        self.quat = torch.from_numpy(windows["quat"]).to(device)
        self.gesture = torch.from_numpy(windows["gesture"]).to(device)
        self.force = torch.from_numpy(windows["force"].astype(np.float32)).to(device)

    def __len__(self):
        return len(self.gesture)


def _accuracy(world, net, batches):
    """CA over this process's (emg, quat, gesture) batches, summed over the processes."""
    net.eval()
    right = total = 0
    with torch.no_grad():
        for emg, quat, y in batches:
            right += int((net(emg, quat).argmax(dim=1) == y).sum())
            total += len(y)
    right, total = world.sum([right, total])
    return right / total if total else 0.0


def _r2(world, net, batches):
    """R^2 of the force over this process's (emg, quat, force) sequence
    batches (zero LSTM state at each start), summed over the processes."""
    net.eval()
    sums = [0.0, 0.0, 0.0, 0.0]  # n, sum y, sum y^2, sum (y - p)^2
    with torch.no_grad():
        for emg, quat, force in batches:
            pred, _ = net(emg, quat)
            y = force.double()
            sums[0] += y.numel()
            sums[1] += float(y.sum())
            sums[2] += float((y * y).sum())
            sums[3] += float(((y - pred.double()) ** 2).sum())
    n, sy, syy, sse = world.sum(sums)
    if n < 2:
        return 0.0
    sst = syy - sy * sy / n
    return 1.0 - sse / sst if sst > 0 else 0.0


class _InMemory:
    """Every window of the recordings in each process (midhmi.TrainingSet),
    sharded each epoch by DistributedSampler."""

    def __init__(self, world, train, validation, test, data, no_force, sequence, seed, options):
        import midhmi

        self.world, self.seed, self.sequence = world, seed, sequence
        s = midhmi.TrainingSet(train=train, validation=validation, test=test, data=data, no_force=no_force, **options)
        self.set = s
        self.tr = _Split(s.windows("train"), world.device)
        self.va = _Split(s.windows("validation"), world.device)
        if len(self.va) == 0:  # as `midhmi train`: selection on the training split
            self.va = self.tr
        self.classes, self.channels, self.window_length = s.classes, s.channels, s.window_length
        self.emg_min, self.emg_max, self.with_force = s.emg_min, s.emg_max, s.with_force
        self.train_windows, self.validation_windows = len(self.tr), len(self.va)
        self.sources, self.metadata, self.options = s.sources, s.metadata(), s.options

    def class_weights(self):
        return _class_weights(self.tr.gesture.cpu().numpy(), len(self.classes))

    def _indices(self, idx):
        return torch.as_tensor(idx, device=self.world.device)

    def adf_batches(self, epoch, batch):
        for idx in _batches(self.world, len(self.tr), batch, epoch, self.seed):
            if len(idx) >= 2:  # the same on every process: DistributedSampler pads to equal shares
                i = self._indices(idx)
                yield self.tr.emg[i], self.tr.quat[i], self.tr.gesture[i]

    def accuracy(self, net, batch=256):
        va, part = self.va, self.world.my_part(len(self.va))
        return _accuracy(self.world, net, ((va.emg[i], va.quat[i], va.gesture[i])
                                           for i in (self._indices(part[b:b + batch]) for b in range(0, len(part), batch))))

    def sequences(self, g):
        return self.set.sequences("train", g, self.sequence)

    def force_statistics(self, g):
        targets = self.tr.force[self._indices(self.sequences(g))].double()
        return float(targets.mean()), max(1.0, float(targets.std(unbiased=False)))

    def mcf_batches(self, g, epoch, batch):
        seqs = self.sequences(g)
        for idx in _batches(self.world, len(seqs), batch, epoch, self.seed):
            w = self._indices(seqs[idx])
            yield self.tr.emg[w], self.tr.quat[w], self.tr.force[w]

    def r2(self, net, g, batch=16):
        # Selection on the validation split's sequences, or (as `midhmi train`) the training ones without any.
        split, seqs = (self.va, self.set.sequences("validation", g, self.sequence)) if self.va is not self.tr else (self.tr, self.sequences(g))
        if len(seqs) == 0:
            split, seqs = self.tr, self.sequences(g)
        part = self.world.my_part(len(seqs))
        return _r2(self.world, net, ((split.emg[w], split.quat[w], split.force[w])
                                     for w in (self._indices(seqs[part[b:b + batch]]) for b in range(0, len(part), batch))))


class _Streamed:
    """The recordings read one at a time by each process (midhmi.torch.stream):
    memory for one recording and the shuffle buffer, whatever the number of people."""

    def __init__(self, world, train, validation, sequence, seed, shuffle_buffer, workers, options):
        from . import stream

        if not train or not all(isinstance(p, (str, os.PathLike)) for p in list(train) + list(validation or [])):
            raise ValueError("midhmi.torch.ddp --stream: give train= (and validation=) as paths of recordings")
        self.world, self.workers, self.shuffle_buffer, self.seed = world, workers, shuffle_buffer, seed
        self.train, self.validation = [str(p) for p in train], [str(p) for p in validation or []]
        if len(self.train) < world.size * max(1, workers):
            raise ValueError("midhmi.torch.ddp --stream: %d training recordings for %d processes x %d workers: every reader "
                             "takes whole recordings and needs at least one" % (len(self.train), world.size, max(1, workers)))
        self.reading = dict(options)
        self.reading.pop("validation_tail", None)  # a stream keeps every window
        self.summary = self._summary(self.train, sequence)
        self.val_summary = self._summary(self.validation, sequence) if self.validation else None
        su = self.summary
        self.classes, self.channels, self.window_length = su["classes"], su["channels"], su["window_length"]
        self.emg_min, self.emg_max, self.with_force = su["emg_min"], su["emg_max"], su["with_force"]
        self.train_windows = int(sum(su["windows"]))
        self.validation_windows = int(sum(self.val_summary["windows"])) if self.val_summary else self.train_windows
        self.sources = {"train": self.train, "validation": self.validation}
        self.metadata, self.options = su["metadata"], su["options"]

    def _summary(self, paths, sequence):
        """stream.summarise() with each process reading its share of the recordings."""
        from . import stream

        mine = {i: stream.summarise_one(paths[i], sequence, **self.reading) for i in range(self.world.rank, len(paths), self.world.size)}
        parts = [None] * self.world.size
        if self.world.distributed:
            torch.distributed.all_gather_object(parts, mine)
        else:
            parts = [mine]
        every = {}
        for p in parts:
            every.update(p)
        return stream.merge([every[i] for i in range(len(paths))])

    def _stream(self, paths, summary, gesture=None, shuffle=True):
        from . import stream

        return stream.RecordingStream(paths, summary, gesture=gesture, shuffle_buffer=self.shuffle_buffer if shuffle else 0,
                                      seed=self.seed, rank=self.world.rank, world_size=self.world.size, **self.reading)

    def _batches(self, st, epoch, batch, fields, steps=None):
        st.set_epoch(epoch)
        loader = DataLoader(st, batch_size=batch, drop_last=steps is not None, num_workers=self.workers)
        for k, b in enumerate(loader):
            if steps is not None and k >= steps:
                break
            yield tuple(b[f].to(self.world.device) for f in fields)

    def class_weights(self):
        counts = np.asarray(self.summary["class_counts"], dtype=np.float64)
        return _class_weights(np.repeat(np.arange(len(counts)), counts.astype(np.int64)), len(counts))

    def adf_batches(self, epoch, batch):
        st = self._stream(self.train, self.summary)
        st.set_epoch(epoch)
        return self._batches(st, epoch, batch, ("emg", "quat", "gesture"), steps=st.steps(batch, max(1, self.workers)))

    def accuracy(self, net, batch=256):
        paths, su = (self.validation, self.val_summary) if self.val_summary else (self.train, self.summary)
        return _accuracy(self.world, net, self._batches(self._stream(paths, su, shuffle=False), 0, batch, ("emg", "quat", "gesture")))

    def sequences(self, g):
        return range(sum(c[g] for c in self.summary["sequences"]))  # only their number is asked for

    def force_statistics(self, g):
        f = self.summary["force"][g]
        return f["mean"], max(1.0, f["sd"])

    def mcf_batches(self, g, epoch, batch):
        st = self._stream(self.train, self.summary, gesture=g)
        st.set_epoch(epoch)
        return self._batches(st, epoch, batch, ("emg", "quat", "force"), steps=st.steps(batch, max(1, self.workers)))

    def r2(self, net, g, batch=16):
        use_val = self.val_summary is not None and sum(c[g] for c in self.val_summary["sequences"]) > 0
        paths, su = (self.validation, self.val_summary) if use_val else (self.train, self.summary)
        return _r2(self.world, net, self._batches(self._stream(paths, su, gesture=g, shuffle=False), 0, batch, ("emg", "quat", "force")))


def _fit(world, net, epochs, lr, min_lr, clip_norm, epoch_batches, step_loss, validate, name, log):
    """The loop every network shares: DDP, Adam, the cosine schedule,
    clipping, model selection on `validate()` (higher is better).
    `epoch_batches(epoch)` gives this process's batches, as many as every other's."""
    model = world.wrap(net)
    opt = torch.optim.Adam(net.parameters(), lr=lr)
    best, best_state, best_epoch = -math.inf, None, -1
    history = []
    for epoch in range(epochs):
        start = time.time()
        for g in opt.param_groups:
            g["lr"] = _cosine(lr, min_lr, epoch, epochs)
        net.train()
        loss_sum, steps = 0.0, 0
        for b in epoch_batches(epoch):
            loss = step_loss(model, b)
            opt.zero_grad()
            loss.backward()
            if clip_norm > 0:
                torch.nn.utils.clip_grad_norm_(net.parameters(), clip_norm)
            opt.step()
            loss_sum += float(loss)
            steps += 1
        world.sync_buffers(net)
        metric = validate()
        loss_sum, steps = world.sum([loss_sum, steps])  # every process takes part in the sums
        history.append({"loss": loss_sum / max(1, steps), "validation": metric})
        improved = metric > best
        if improved:
            best, best_state, best_epoch = metric, copy.deepcopy(net.state_dict()), epoch
        if log:
            log("%-10s epoch %3d/%-3d loss %.4f  val %.3f  %.1fs%s" % (
                name, epoch + 1, epochs, history[-1]["loss"], metric, time.time() - start, "  *" if improved else ""))
    net.load_state_dict(best_state)
    net.eval()
    return {"best_epoch": best_epoch + 1, "validation": best, "epochs": history}


def train_ddp(train=None, validation=None, test=None, data=None, out=None, *, epochs=50, force_epochs=30, batch=32,
              force_batch=8, sequence=8, lr=1e-3, min_lr=1e-5, clip_norm=1.0, dropout=0.0, seed=1, no_force=False,
              backend=None, device=None, report_dir=None, stream=False, shuffle_buffer=4096, workers=0, log=print,
              **options):
    """Trains ADF-Net and the MCF-Nets with DistributedDataParallel.

    Recordings (paths or midhmi.Recording) as midhmi.train() takes them
    (train=, validation=, test= or data=); ``options`` are the data and
    network options of midhmi.train() (fusion, no_attention, force_fusion,
    window, step, hidden, kernel, fe_blocks, lstm_hidden, preprocessing,
    mains, wrist, q_offset, validation_tail). ``batch`` windows (ADF-Net) and
    ``force_batch`` sequences of ``sequence`` windows (MCF-Net) per process
    and step. With ``stream``, train= and validation= are paths read one
    recording at a time (midhmi.torch.stream, ``shuffle_buffer`` items,
    ``workers`` DataLoader workers per process) instead of every window in
    every process; without validation= the selection is on the training
    windows. Rank 0 writes ``out``; ``report_dir`` gets one JSON per rank
    (its state digest and metrics). Returns (networks, report); every rank
    ends with the same networks (checked: RuntimeError otherwise).
    """
    import midhmi  # the extension: the C++ windows

    world = _World(backend, device)
    try:
        if stream:
            if data is not None or test is not None:
                raise ValueError("midhmi.torch.ddp --stream: give train= and validation= (no data= or test=)")
            if no_force:
                options["no_force"] = True
            src = _Streamed(world, train, validation, sequence, seed, shuffle_buffer, workers, options)
        else:
            src = _InMemory(world, train, validation, test, data, no_force, sequence, seed, options)
        o = src.options
        if log and world.rank == 0:
            log("midhmi.torch.ddp: %d processes (%s, %s)%s; %d training, %d validation windows of %d x %d" % (
                world.size, dist.get_backend() if world.distributed else "single", world.device, ", streamed" if stream else "",
                src.train_windows, src.validation_windows, src.channels, src.window_length))
        attention = not o["no_attention"]
        networks, report = {}, {}

        torch.manual_seed(seed)
        adf = AdfNet({"emg_channels": src.channels, "classes": src.classes, "kernel": o["kernel"], "fe_blocks": o["fe_blocks"],
                      "attention": attention, "hidden": o["hidden"], "fusion": o["fusion"]}, dropout=dropout).to(world.device)
        with torch.no_grad():
            adf.norm.emg_min.copy_(torch.from_numpy(src.emg_min))
            adf.norm.emg_max.copy_(torch.from_numpy(src.emg_max))
        weights = torch.tensor(src.class_weights(), dtype=torch.float32, device=world.device)

        def adf_loss(model, b):
            emg, quat, gesture = b
            return F.cross_entropy(model(emg, quat), gesture, weight=weights)

        report["adf"] = _fit(world, adf, epochs, lr, min_lr, clip_norm, lambda e: src.adf_batches(e, batch), adf_loss,
                             lambda: src.accuracy(adf), "adf", log if world.rank == 0 else None)
        networks["adf"] = adf

        if src.with_force:
            force_fusion = o["force_fusion"] or ("emg_only" if o["fusion"] == "emg_only" else "dual")
            for g, name in enumerate(src.classes):
                if name.lower() in REST_NAMES:
                    continue
                if len(src.sequences(g)) == 0:
                    raise midhmi.InputError("mcf.%s: no training data for gesture '%s' (no run of %d consecutive windows of it)"
                                            % (name, name, sequence))
                mean, scale = src.force_statistics(g)
                torch.manual_seed(seed + 1 + g)
                mcf = McfNet({"gesture": name, "emg_channels": src.channels, "kernel": o["kernel"], "fe_blocks": o["fe_blocks"],
                              "attention": attention, "lstm_hidden": o["lstm_hidden"], "fusion": force_fusion}).to(world.device)
                with torch.no_grad():
                    mcf.norm.emg_min.copy_(torch.from_numpy(src.emg_min))
                    mcf.norm.emg_max.copy_(torch.from_numpy(src.emg_max))
                    mcf.norm.force_scale.fill_(scale)
                    mcf.norm.force_offset.fill_(mean)

                def mcf_loss(model, b, scale=scale):
                    emg, quat, force = b
                    pred, _ = model(emg, quat)
                    return (((pred - force) / scale) ** 2).mean()

                report["mcf." + name] = _fit(world, mcf, force_epochs, lr, min_lr, clip_norm,
                                             lambda e, g=g: src.mcf_batches(g, e, force_batch), mcf_loss,
                                             lambda mcf=mcf, g=g: src.r2(mcf, g), "mcf." + name, log if world.rank == 0 else None)
                networks["mcf." + name] = mcf

        digest = state_digest(networks)
        digests = [None] * world.size
        if world.distributed:
            dist.all_gather_object(digests, digest)
        else:
            digests = [digest]
        if any(d != digest for d in digests):
            raise RuntimeError("midhmi.torch.ddp: the processes ended with different networks: %s" % digests)
        summary = {"rank": world.rank, "world_size": world.size, "digest": digest, "networks": report, "streamed": bool(stream),
                   "train_windows": src.train_windows, "validation_windows": src.validation_windows, "sources": src.sources}
        if report_dir:
            os.makedirs(report_dir, exist_ok=True)
            with open(os.path.join(report_dir, "rank%d.json" % world.rank), "w") as f:
                json.dump(summary, f, indent=2)
        if out and world.rank == 0:
            meta = src.metadata
            save_model(out, {k: v.cpu() for k, v in networks.items()}, preprocessing=meta["preprocessing"],
                       window=meta["window"], calibration=meta["calibration"], wrist=meta["wrist"])
            if log:
                log("midhmi.torch.ddp: wrote %s (%s)" % (out, ", ".join(networks)))
        if world.distributed:
            dist.barrier()
        return networks, summary
    finally:
        if world.owns_group:
            dist.destroy_process_group()


def _list(text):
    return [x for x in text.split(",") if x] if text else None


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m midhmi.torch.ddp", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", help="recordings (comma-separated), split 3:1:1 by session within each subject")
    p.add_argument("--train", help="training recordings (comma-separated)")
    p.add_argument("--val", help="validation recordings (default: a held-out tail of each training segment)")
    p.add_argument("--test", help="test recordings")
    p.add_argument("--out", required=True, help="the model file to write")
    p.add_argument("--epochs", type=int, default=50, help="ADF-Net epochs")
    p.add_argument("--force-epochs", type=int, default=30, help="MCF-Net epochs")
    p.add_argument("--batch", type=int, default=32, help="ADF-Net windows per process and step")
    p.add_argument("--force-batch", type=int, default=8, help="MCF-Net sequences per process and step")
    p.add_argument("--sequence", type=int, default=8, help="MCF-Net windows per sequence")
    p.add_argument("--lr", type=float, default=1e-3, help="Adam's learning rate (cosine to 1e-5)")
    p.add_argument("--dropout", type=float, default=0.0, help="ADF-Net dropout before fc2")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--no-force", action="store_true", help="skip the MCF-Nets")
    p.add_argument("--fusion", default="dual", choices=["dual", "data", "feature", "emg_only"])
    p.add_argument("--no-attention", action="store_true")
    p.add_argument("--force-fusion", choices=["dual", "emg_only"])
    p.add_argument("--window", type=float, default=0.075, help="window length, s")
    p.add_argument("--step", type=float, default=0.0375, help="window step, s")
    p.add_argument("--hidden", type=int, default=128)
    p.add_argument("--kernel", type=int, default=5)
    p.add_argument("--fe-blocks", type=int, default=2)
    p.add_argument("--lstm-hidden", type=int, default=64)
    p.add_argument("--preprocessing", default="auto", help="auto, none or a JSON file (as midhmi train)")
    p.add_argument("--mains", type=float, default=50.0)
    p.add_argument("--wrist", default="relative", choices=["relative", "paper"])
    p.add_argument("--validation-tail", type=float, default=0.2)
    p.add_argument("--threads", type=int, default=0, help="torch threads per process (0: PyTorch's default)")
    p.add_argument("--backend", help="torch.distributed backend (default: nccl on GPUs, gloo on CPUs)")
    p.add_argument("--device", help="cpu, cuda:N (default: this process's GPU when there is one)")
    p.add_argument("--report", help="a folder for one JSON per process: state digest and metrics")
    p.add_argument("--stream", action="store_true",
                   help="read the recordings one at a time in each process (midhmi.torch.stream), not every window in memory")
    p.add_argument("--shuffle-buffer", type=int, default=4096, help="with --stream: windows (sequences) in the shuffle buffer")
    p.add_argument("--workers", type=int, default=0, help="with --stream: DataLoader worker processes per process")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    if a.threads > 0:
        torch.set_num_threads(a.threads)
    train_ddp(train=_list(a.train), validation=_list(a.val), test=_list(a.test), data=_list(a.data), out=a.out,
              epochs=a.epochs, force_epochs=a.force_epochs, batch=a.batch, force_batch=a.force_batch, sequence=a.sequence,
              lr=a.lr, dropout=a.dropout, seed=a.seed, no_force=a.no_force, backend=a.backend, device=a.device,
              report_dir=a.report, stream=a.stream, shuffle_buffer=a.shuffle_buffer, workers=a.workers, log=None if a.quiet else (lambda s: print(s, file=sys.stderr, flush=True)),
              fusion=a.fusion, no_attention=a.no_attention, force_fusion=a.force_fusion, window=a.window, step=a.step,
              hidden=a.hidden, kernel=a.kernel, fe_blocks=a.fe_blocks, lstm_hidden=a.lstm_hidden,
              preprocessing=a.preprocessing, mains=a.mains, wrist=a.wrist, validation_tail=a.validation_tail)
    return 0


if __name__ == "__main__":
    sys.exit(main())
