#!/usr/bin/env python3
"""MiniSom side of `yamabico bench som` (run by yamabico_bench_som, not by hand).

Trains MiniSom on exactly the data, initial weights, sample order, Gaussian neighbourhood and
schedules the C++ side used, and prints one JSON line: training time, time per winner search,
quantization error, and the final weights (written to --out-weights for the comparison).
Data files are raw little-endian float64, row-major.
"""
import argparse
import json
import sys
import time


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--data", required=True, help="N x inputs samples in training order")
    p.add_argument("--init", required=True, help="cols x rows x inputs initial weights (MiniSom layout)")
    p.add_argument("--inputs", type=int, default=7)
    p.add_argument("--cols", type=int, required=True)
    p.add_argument("--rows", type=int, required=True)
    p.add_argument("--topology", choices=["rectangular", "hexagonal"], default="rectangular")
    p.add_argument("--sigma", type=float, required=True)
    p.add_argument("--learning-rate", type=float, required=True)
    p.add_argument("--iterations", type=int, required=True)
    p.add_argument("--runs", type=int, default=1)
    p.add_argument("--winner-searches", type=int, default=20000)
    p.add_argument("--out-weights", required=True)
    a = p.parse_args()

    try:
        import numpy as np
        import minisom
        from minisom import MiniSom
    except ImportError as e:
        print(json.dumps({"error": "cannot import MiniSom (%s): install it with "
                          "`/usr/bin/python3 -m pip install --break-system-packages minisom`" % e}))
        return 1

    data = np.fromfile(a.data, dtype="<f8").reshape(-1, a.inputs)
    init = np.fromfile(a.init, dtype="<f8").reshape(a.cols, a.rows, a.inputs)
    best = None
    for run in range(a.runs):
        som = MiniSom(a.cols, a.rows, a.inputs, sigma=a.sigma, learning_rate=a.learning_rate,
                      neighborhood_function="gaussian", topology=a.topology,
                      activation_distance="euclidean", decay_function="asymptotic_decay",
                      sigma_decay_function="asymptotic_decay", random_seed=1)
        som._weights = init.copy()
        t0 = time.perf_counter()
        som.train(data, a.iterations, random_order=False)  # the data is already in training order
        seconds = time.perf_counter() - t0
        print("minisom: run %d: %.3f s" % (run + 1, seconds), file=sys.stderr)
        best = seconds if best is None else min(best, seconds)
    n = min(a.winner_searches, len(data))
    t0 = time.perf_counter()
    for i in range(n):
        som.winner(data[i])
    winner_us = (time.perf_counter() - t0) / n * 1e6
    qe = float(som.quantization_error(data))
    som.get_weights().astype("<f8").tofile(a.out_weights)
    print(json.dumps({
        "version": getattr(minisom, "__version__", None) or _dist_version("minisom"),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "train_seconds": best,
        "runs": a.runs,
        "us_per_update": best / a.iterations * 1e6,
        "us_per_winner": winner_us,
        "quantization_error": qe,
    }))
    return 0


def _dist_version(name):
    try:
        from importlib.metadata import version
        return version(name)
    except Exception:  # noqa: BLE001 - only informative
        return None


if __name__ == "__main__":
    sys.exit(main())
