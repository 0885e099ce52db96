"""The examples run as a user runs them: detect.py prints the grasps predict_grasp finds and
writes its overlay PNG; train_small.py trains with its progress bar and scores the run."""

import json
import os
import pathlib
import subprocess
import sys

import numpy as np

import vqgrasp

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def run(script, *args, cwd):
    done = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], cwd=cwd,
                          env=dict(os.environ), capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_detect_py_prints_the_best_grasp_and_writes_the_overlay(released, cornell, tmp_path, tool_json):
    image, depth = cornell / "pcd0150r.png", cornell / "pcd0150d.tiff"
    out = run("detect.py", image, "--checkpoint", released, "--depth", depth, "--grasps", 2,
              "--overlay", tmp_path / "grasps.png", cwd=tmp_path)
    lines = out.splitlines()
    theirs = tool_json("predict_grasp", image, "--checkpoint", released, "--depth", depth,
                       "--grasps", 2)["grasps"]
    assert [json.loads(line.split(": ", 1)[1]) for line in lines[:-1]] == theirs
    assert lines[-1] == f"overlay: {tmp_path / 'grasps.png'}"
    picture = vqgrasp.read_image(tmp_path / "grasps.png")
    assert picture.shape[1] > 640 and picture.shape[0] >= 480  # the image and the maps beside it
    assert (picture[:480, :640] != vqgrasp.read_image(image)).any(), "the grasps are drawn"


def test_train_small_py_trains_with_a_progress_bar(made, tmp_path):
    out = run("train_small.py", "--out", tmp_path / "run", "--epochs", 2, "--data", made / "data",
              cwd=tmp_path)
    assert "[" + "#" * 30 + "] grasp 2/2 loss" in out
    assert "held-out images: accuracy" in out
    assert (tmp_path / "run" / "best.safetensors").exists()
    history = json.loads((tmp_path / "run" / "history.json").read_text())["epochs"]
    assert len(history) == 2 and np.isfinite([e["mean_loss"] for e in history]).all()
