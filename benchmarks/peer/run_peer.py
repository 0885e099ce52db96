"""Measures vqgrasp and PyTorch on the same workloads (inference, training step, detection end to
end on a 640x480 image in memory, and prediction from a 640x480 PNG read every call) in one run, alternating rounds of each, and writes the ratio
table into its own section of docs/performance.md.

  /usr/bin/python3 benchmarks/peer/run_peer.py [--bench build/bin/vqgrasp_bench] [--rounds 4]
      [--repetitions 5] [--threads 2] [--precision bf16] [--workloads inference,train_step]

--precision bf16 runs both in mixed precision (vqgrasp with VQG_PRECISION=bf16, PyTorch under CPU
autocast to bfloat16), inference and training steps only, into a section of its own.

Each round runs every workload once in each library (in a fresh process, so peak memory is per
workload and process); PyTorch figures are the minimum and median over all its runs
(rounds x repetitions >= 20), ours likewise. Needs Debian's python3-torch.
"""
import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
WORKLOADS = [("ggcnn", "inference", 1), ("ggcnn2", "inference", 1), ("vqvae", "inference", 1),
             ("rggcnn2", "inference", 1), ("ggcnn", "train_step", 8), ("ggcnn2", "train_step", 8),
             ("vqvae", "train_step", 8), ("rggcnn2", "train_step", 8), ("ggcnn", "detect", 1),
             ("ggcnn2", "detect", 1), ("rggcnn2", "detect", 1), ("ggcnn", "predict", 1),
             ("ggcnn2", "predict", 1), ("rggcnn2", "predict", 1)]
# predict's file: a real Cornell image (640x480) when the shared data is there.
CORNELL_IMAGE = os.path.join(os.path.dirname(ROOT), "shared", "data", "cornell_real", "01",
                             "pcd0100r.png")


def markers(precision):
    tag = "peer-comparison" if precision == "fp32" else "peer-comparison-" + precision
    return f"<!-- {tag}:begin -->", f"<!-- {tag}:end -->"


def run_json(command, env=None):
    out = subprocess.run(command, check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(out)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bench", default=os.path.join(ROOT, "build", "bin", "vqgrasp_bench"))
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--size", type=int, default=300)
    parser.add_argument("--doc", default=os.path.join(ROOT, "docs", "performance.md"))
    parser.add_argument("--precision", choices=["fp32", "bf16"], default="fp32")
    parser.add_argument("--workloads", help="the workloads to run, comma-separated (default: all; "
                        "inference and train_step in bf16)")
    args = parser.parse_args()
    kinds = (args.workloads.split(",") if args.workloads
             else ["inference", "train_step"] if args.precision == "bf16" else None)
    workloads = [w for w in WORKLOADS if kinds is None or w[1] in kinds]
    if not workloads:
        parser.error("--workloads names none of " + ", ".join(sorted({w[1] for w in WORKLOADS})))
    ours_env = dict(os.environ, VQG_PRECISION=args.precision)
    BEGIN, END = markers(args.precision)

    ours = {w: {"times": [], "rss": 0.0} for w in workloads}
    theirs = {w: {"times": [], "rss": 0.0} for w in workloads}
    matmul = []
    config = None
    for r in range(args.rounds):
        for model, workload, batch in workloads:
            key = (model, workload, batch)
            common = ["--model", model, "--workload", workload, "--batch", str(batch),
                      "--size", str(args.size), "--threads", str(args.threads),
                      "--repetitions", str(args.repetitions)]
            if workload == "predict" and os.path.exists(CORNELL_IMAGE):
                common += ["--image", CORNELL_IMAGE]
            mine = run_json([args.bench, *common, "--json"], ours_env)
            matmul.append(mine["matmul_gflops"])
            result = mine["results"][0]
            ours[key]["times"] += result["ms_per_image_runs"]
            ours[key]["rss"] = max(ours[key]["rss"], result["peak_rss_mib"])
            ours[key]["gflop_per_image"] = result["gflop_per_image"]
            peer = run_json([sys.executable, os.path.join(HERE, "pytorch_workloads.py"), *common,
                             "--precision", args.precision])
            theirs[key]["times"] += peer["runs_ms"]
            theirs[key]["rss"] = max(theirs[key]["rss"], peer["peak_rss_mib"])
            config = peer
            print(f"round {r + 1}/{args.rounds} {model} {workload}: ours "
                  f"{statistics.median(result['ms_per_image_runs']):.1f} ms, torch "
                  f"{statistics.median(peer['runs_ms']):.1f} ms per image", file=sys.stderr)

    rate = statistics.median(matmul)
    flags = "" if args.precision == "fp32" else f" --precision {args.precision}"
    title = ("## vqgrasp against PyTorch (benchmarks/peer)" if args.precision == "fp32" else
             f"## vqgrasp against PyTorch in {args.precision} (benchmarks/peer --precision "
             f"{args.precision})")
    what = ("" if args.precision == "fp32" else
            " Both in mixed precision: vqgrasp's convolutions in bf16 on oneDNN "
            "(VQG_PRECISION=bf16), PyTorch under CPU autocast to bfloat16 (its convolutions in "
            "bf16 on oneDNN too), fp32 weights and optimiser in both.")
    lines = [BEGIN, title, "",
             f"Measured {datetime.date.today().isoformat()} with "
             f"`/usr/bin/python3 benchmarks/peer/run_peer.py --rounds {args.rounds} "
             f"--repetitions {args.repetitions} --threads {args.threads}{flags}`: {args.rounds} "
             f"alternating rounds, {args.rounds * args.repetitions} timed runs per library and "
             f"workload, {args.threads} threads, {args.size}x{args.size} RGB.{what} Eigen float "
             f"matmul (2048^3, same threads, median of the rounds): {rate:.0f} GFLOP/s.", "",
             "| model | workload | batch | ours min / median ms per image | GFLOP/s (of matmul) "
             "| PyTorch min / median ms | median ratio (torch / ours) | ours vs torch best "
             "| peak RSS ours / torch MiB |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for key in workloads:
        model, workload, batch = key
        o, t = ours[key], theirs[key]
        o_min, o_med = min(o["times"]), statistics.median(o["times"])
        t_min, t_med = min(t["times"]), statistics.median(t["times"])
        gflops = o["gflop_per_image"] / (o_med / 1000.0)
        lines.append(f"| {model} | {workload} | {batch} | {o_min:.1f} / {o_med:.1f} | "
                     f"{gflops:.0f} ({gflops / rate:.0%}) | {t_min:.1f} / {t_med:.1f} | "
                     f"{t_med / o_med:.2f}x | {t_min / o_med:.2f}x | {o['rss']:.0f} / {t['rss']:.0f} |")
    lines += ["", "Peak RSS is of each whole process (the Python one includes its interpreter and "
              "torch). PyTorch " + config["torch"] + ", threads " + str(config["threads"]) + "; its "
              "build configuration (BLAS, oneDNN):", "", "```", config["config"].strip(), "```", END]
    section = "\n".join(lines) + "\n"
    text = open(args.doc).read() if os.path.exists(args.doc) else "# Performance\n\n"
    if BEGIN in text:
        text = text[:text.index(BEGIN)] + section + text[text.index(END) + len(END) + 1:]
    else:
        text = text.rstrip("\n") + "\n\n" + section
    with open(args.doc, "w") as out:
        out.write(text)
    print(section)


if __name__ == "__main__":
    main()
