#!/usr/bin/env python3
"""midhmi against PyTorch on the same machine, in the same run.

Inference, batch 1, one thread (torch.set_num_threads(1), eval, no_grad):
ADF-Net dual with attention (Cs 64, Ci 4, T 150, kernel 5, 2 blocks),
MCF-Net dual per window step, and the stationarity MLP per sample. The C++
figures come from bench_nn_bench (Google Benchmark, JSON output).

    /usr/bin/python3 bench/torch_compare.py [--build build]

With --training: one optimiser step (forward, loss, backward, gradient
clipping at 1.0, Adam) of ADF-Net dual with attention on a batch of 32
windows (T 150) and of MCF-Net dual on 4 sequences of 8 windows, in
training mode, with 1 and 2 threads (torch.set_num_threads), against
bench_train_bench: windows per second.

    /usr/bin/python3 bench/torch_compare.py --training [--build build]

Needs Debian's python3-torch and a built build/bench/bench_nn_bench
(bench_train_bench for --training).
"""
import argparse
import json
import os
import subprocess
import sys
import time

import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))
from midhmi.torch.adfnet import AdfNet  # noqa: E402
from midhmi.torch.mcfnet import McfNet  # noqa: E402
from midhmi.torch.stationarity_mlp import StationarityMlp  # noqa: E402

CLASSES = ["Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"]


def percentiles(fn, iterations, warmup=30):
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(iterations):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e6)
    times.sort()
    return times[len(times) // 2], times[min(len(times) - 1, len(times) * 99 // 100)]


def torch_figures():
    torch.set_num_threads(1)
    torch.manual_seed(0)
    adf = AdfNet({"emg_channels": 64, "quat_channels": 4, "classes": CLASSES, "kernel": 5, "fe_blocks": 2,
                  "attention": True, "reduction": 4, "hidden": 128, "fusion": "dual"}).eval()
    mcf = McfNet({"gesture": "CG", "emg_channels": 64, "quat_channels": 4, "kernel": 5, "fe_blocks": 2,
                  "attention": True, "temporal_kernel": 7, "lstm_hidden": 64, "fusion": "dual"}).eval()
    mlp = StationarityMlp().eval()
    emg = torch.rand(1, 64, 150) * 100
    quat = torch.nn.functional.normalize(torch.randn(1, 4, 150), dim=1)
    emg_seq, quat_seq = emg[:, None], quat[:, None]  # one window of a sequence
    imu = torch.randn(1, 36)
    out = {}
    with torch.no_grad():
        out["BM_AdfNetDualAttention"] = percentiles(lambda: adf(emg, quat), 300)
        state = [None]

        def mcf_step():
            _, state[0] = mcf(emg_seq, quat_seq, state[0])

        out["BM_McfNetDualStep"] = percentiles(mcf_step, 300)
        out["BM_StationarityMlp"] = percentiles(lambda: mlp(imu), 3000)
    return out


def cpp_figures(build):
    exe = os.path.join(build, "bench", "bench_nn_bench")
    if not os.path.exists(exe):
        sys.exit(f"{exe} not found: build first (make, or cmake --build {build})")
    raw = subprocess.run([exe, "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    figures = {}
    for b in json.loads(raw)["benchmarks"]:
        name = b["name"].split("/")[0]
        figures[name] = b
    return figures


ADF_CONFIG = {"emg_channels": 64, "quat_channels": 4, "classes": CLASSES, "kernel": 5, "fe_blocks": 2,
              "attention": True, "reduction": 4, "hidden": 128, "fusion": "dual"}
MCF_CONFIG = {"gesture": "CG", "emg_channels": 64, "quat_channels": 4, "kernel": 5, "fe_blocks": 2,
              "attention": True, "temporal_kernel": 7, "lstm_hidden": 64, "fusion": "dual"}


def torch_training(threads, steps=20):
    """Windows per second of one training step, median over `steps`."""
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    out = {}
    adf = AdfNet(ADF_CONFIG).train()
    emg = torch.randn(32, 64, 150) * 50
    quat = torch.nn.functional.normalize(torch.randn(32, 4, 150), dim=1)
    target = torch.arange(32) % 8
    opt = torch.optim.Adam(adf.parameters(), lr=1e-3)

    def adf_step():
        opt.zero_grad()
        loss = torch.nn.functional.cross_entropy(adf(emg, quat), target)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(adf.parameters(), 1.0)
        opt.step()

    p50, _ = percentiles(adf_step, steps, warmup=3)
    out["BM_AdfNetDualTrainStep"] = 32 / (p50 * 1e-6)
    mcf = McfNet(MCF_CONFIG).train()
    emg_seq = torch.randn(4, 8, 64, 150) * 50
    quat_seq = torch.nn.functional.normalize(torch.randn(4, 8, 4, 150), dim=2)
    force = torch.full((4, 8), 5.0)
    opt2 = torch.optim.Adam(mcf.parameters(), lr=1e-3)

    def mcf_step():
        opt2.zero_grad()
        f, _ = mcf(emg_seq, quat_seq)
        loss = torch.nn.functional.mse_loss(f.reshape(4, 8), force)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(mcf.parameters(), 1.0)
        opt2.step()

    p50, _ = percentiles(mcf_step, steps, warmup=3)
    out["BM_McfNetDualTrainStep"] = 32 / (p50 * 1e-6)
    return out


def training_table(build):
    exe = os.path.join(build, "bench", "bench_train_bench")
    if not os.path.exists(exe):
        sys.exit(f"{exe} not found: build first (make, or cmake --build {build})")
    raw = subprocess.run([exe, "--benchmark_format=json", "--benchmark_min_time=2"], check=True, capture_output=True,
                         text=True).stdout
    cpp = {}
    for b in json.loads(raw)["benchmarks"]:
        name, arg = b["name"].split("/")[0], int(b["name"].split("/")[1])
        cpp[(name, arg)] = b["windows/s"]
    print(f"torch {torch.__version__}; one training step (forward, loss, backward, clipping, Adam)\n")
    print("| network and batch | threads | midhmi (windows/s) | PyTorch (windows/s) | midhmi / PyTorch |")
    print("|---|---:|---:|---:|---:|")
    for threads in (1, 2):
        tor = torch_training(threads)
        for name, label in [("BM_AdfNetDualTrainStep", "ADF-Net dual, attention, 32 windows of 150"),
                            ("BM_McfNetDualTrainStep", "MCF-Net dual, attention, 4 sequences of 8 windows")]:
            c = cpp[(name, threads)]
            print(f"| {label} | {threads} | {c:.0f} | {tor[name]:.0f} | {c / tor[name]:.2f} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(HERE, "..", "build"))
    parser.add_argument("--training", action="store_true", help="training throughput instead of inference latency")
    args = parser.parse_args()
    if args.training:
        training_table(args.build)
        return
    cpp = cpp_figures(args.build)
    tor = torch_figures()
    peak = cpp["BM_PeakFp32Fma"]["GFLOP/s"]
    print(f"torch {torch.__version__}, 1 thread; measured single-core fp32 FMA peak of this build: {peak:.1f} GFLOP/s\n")
    print("| network | midhmi p50 (us) | midhmi p99 (us) | PyTorch p50 (us) | PyTorch p99 (us) | speed-up (p50) |"
          " MFLOP | midhmi GFLOP/s | % of peak |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name, label in [("BM_AdfNetDualAttention", "ADF-Net dual, attention, per window"),
                        ("BM_McfNetDualStep", "MCF-Net dual, per window step"),
                        ("BM_StationarityMlp", "stationarity MLP, per sample")]:
        c = cpp[name]
        t50, t99 = tor[name]
        print(f"| {label} | {c['p50_us']:.1f} | {c['p99_us']:.1f} | {t50:.1f} | {t99:.1f} | {t50 / c['p50_us']:.1f}x |"
              f" {c['MFLOP']:.2f} | {c['GFLOP/s']:.1f} | {100 * c['GFLOP/s'] / peak:.0f} % |")


if __name__ == "__main__":
    main()
