#!/usr/bin/env python3
"""The binding's overhead per call: model.detect on one image against the C++ call it makes
(detect::detect_in_window, timed by bench_detect_cpp on the same checkpoint, image and depth),
each N calls after a warm-up in alternating rounds, medians in milliseconds and their ratios,
as JSON; an RGB array (copied once to B, G, R) and a B, G, R one (bgr=True: viewed). Run it on one
thread (VQG_THREADS=1) on a quiet machine; docs/python.md has the figures.

    VQG_THREADS=1 PYTHONPATH=build/python /usr/bin/python3 python/benchmarks/bench_detect.py \\
        CHECKPOINT IMAGE [--depth D.tiff] [--calls 50] [--rounds 3] [--cpp build/python/bench_detect_cpp]
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import time

import vqgrasp


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoint")
    parser.add_argument("image")
    parser.add_argument("--depth")
    parser.add_argument("--calls", type=int, default=50, help="calls per round")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--cpp", default=str(pathlib.Path(vqgrasp.__file__).parents[1] / "bench_detect_cpp"))
    args = parser.parse_args()

    model = vqgrasp.load(args.checkpoint)
    rgb = vqgrasp.read_image(args.image)
    bgr = rgb[:, :, ::-1].copy()  # as cv2.imread gives it: viewed by the binding, not copied
    depth = vqgrasp.read_depth(args.depth) if args.depth else None

    def timed(call):
        call()  # warm-up
        times = []
        for _ in range(args.calls):
            start = time.perf_counter()
            call()
            times.append(1000 * (time.perf_counter() - start))
        return times

    # Rounds alternate the three so that a change in the machine's load falls on all of them.
    runs = {"python_rgb": [], "python_bgr": [], "cpp": []}
    for _ in range(args.rounds):
        runs["python_rgb"] += timed(lambda: model.detect(rgb, depth))
        runs["python_bgr"] += timed(lambda: model.detect(bgr, depth, bgr=True))
        cpp = subprocess.run([args.cpp, args.checkpoint, args.image, args.depth or "-",
                              str(args.calls)], check=True, capture_output=True, text=True)
        runs["cpp"] += json.loads(cpp.stdout)["times_ms"]
    medians = {name: statistics.median(times) for name, times in runs.items()}
    print(json.dumps({"threads": vqgrasp.threads(), "model": model.name,
                      "input": f"{model.input} {model.crop_size} -> {model.input_size}",
                      "calls_each": args.calls * args.rounds, "median_ms": medians,
                      "ratio_rgb": medians["python_rgb"] / medians["cpp"],
                      "ratio_bgr": medians["python_bgr"] / medians["cpp"]}, indent=1))


if __name__ == "__main__":
    main()
