#!/usr/bin/env python3
"""Peak memory of reading training windows in Python (docs/training.md, "The
stream"): one epoch of midhmi.torch.stream through a DataLoader, or
midhmi.TrainingSet holding every window, over the first N people of the
simulation scripts/train-memory.sh writes (two sessions each).

    PYTHONPATH=build/python /usr/bin/python3 scripts/stream-memory.py stream|memory N [SIM_DIR]
"""

import resource
import sys
import time

import midhmi


def main():
    how, n = sys.argv[1], int(sys.argv[2])
    sim = sys.argv[3] if len(sys.argv) > 3 else "/tmp/midhmi-train-memory/sim"
    paths = ["%s/S%02d_session%d.h5" % (sim, s, k) for s in range(1, n + 1) for k in (1, 2)]
    t0 = time.time()
    if how == "memory":
        windows = len(midhmi.TrainingSet(train=paths, validation=[paths[-1]]).windows("train")["gesture"])
    elif how == "stream":
        from torch.utils.data import DataLoader
        from midhmi.torch.stream import RecordingStream, summarise
        summary = summarise(paths)
        windows = sum(len(b["gesture"]) for b in DataLoader(RecordingStream(paths, summary, rank=0, world_size=1), batch_size=32))
    else:
        sys.exit("first argument: stream or memory")
    print("%s, %d people: %d windows, peak RSS %.2f GB, %.0f s" % (
        how, n, windows, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6, time.time() - t0))


if __name__ == "__main__":
    main()
