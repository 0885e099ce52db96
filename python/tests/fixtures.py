"""The shared inputs of the pytest suite, made once by the C++ tools into one folder (ctest's
python.fixtures makes them before the tests; conftest.py makes them when pytest runs alone): a
tiny synthetic Cornell set, GGCNN2 runs trained on it by train_rggcnn2 (RGB and RGB-D), a
camera-to-robot mapping from calibrate_mapping, and dougsm/ggcnn's released GG-CNN2 imported by
import_checkpoint (when shared data has it)."""

import json
import os
import pathlib
import subprocess
import sys

BINARY_DIR = pathlib.Path(os.environ.get("VQG_BINARY_DIR", pathlib.Path(__file__).resolve().parents[2] / "build"))
SOURCE_DIR = pathlib.Path(os.environ.get("VQG_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SHARED_DIR = pathlib.Path(os.environ.get("VQG_SHARED_DATA_DIR", SOURCE_DIR.parent / "shared" / "data"))
FIXTURE_DIR = pathlib.Path(os.environ.get("VQG_PYTHON_FIXTURES", BINARY_DIR / "python" / "test_fixtures"))
RELEASED_GGCNN2 = SHARED_DIR / "pretrained" / "dougsm_ggcnn" / "ggcnn2_epoch_50_cornell_statedict.pt"
CORNELL = SHARED_DIR / "cornell" / "01"


def tool(name, *args, check=True):
    """Runs build/bin/NAME with one thread; returns the completed process (text)."""
    env = dict(os.environ, VQG_THREADS="1")
    done = subprocess.run([str(BINARY_DIR / "bin" / name), *map(str, args)], env=env,
                          capture_output=True, text=True, timeout=300)
    if check and done.returncode != 0:
        raise RuntimeError(f"{name} {' '.join(map(str, args))}: exit {done.returncode}\n{done.stderr}")
    return done


def tool_json(name, *args, check=True):
    """The JSON object a tool prints with --json."""
    return json.loads(tool(name, *args, "--json", check=check).stdout)


def make(folder=FIXTURE_DIR):
    """Makes the fixtures in `folder` unless a previous call finished them."""
    folder = pathlib.Path(folder)
    if (folder / "done").exists():
        return folder
    folder.mkdir(parents=True, exist_ok=True)
    if not (folder / "data").exists():
        tool("make_synthetic_cornell", "--out", folder / "data", "--count", 6, "--seed", 1)
    for name, extra in (("rgb_run", ()), ("rgbd_run", ("--input", "rgbd"))):
        if not (folder / name / "best.safetensors").exists():
            tool("train_rggcnn2", "--model", "ggcnn2", "--data", folder / "data", "--epochs", 1,
                 "--batch", 2, "--crop", 240, "--size", 32, "--val-share", 0, "--workers", 1,
                 "--out", folder / name, *extra)
    tool("calibrate_mapping", "synthesize", "--output", folder / "observations.csv")
    tool("calibrate_mapping", "fit", "--observations", folder / "observations.csv",
         "--rigid-output", folder / "rigid.yaml")
    if RELEASED_GGCNN2.exists():
        tool("import_checkpoint", "--model", "ggcnn2", RELEASED_GGCNN2,
             folder / "ggcnn2_released.safetensors")
    (folder / "done").write_text("made by python/tests/fixtures.py\n")
    return folder


if __name__ == "__main__":
    print(make(sys.argv[1] if len(sys.argv) > 1 else FIXTURE_DIR))
