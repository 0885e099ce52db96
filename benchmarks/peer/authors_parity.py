"""Runs the authors' own code on Cornell folder 01 and writes the fixtures that vqgrasp's parity
test compares against (issue 29, item 3: parity with the authors' code, not a re-implementation).

Networks: dougsm/ggcnn's released GG-CNN and GG-CNN2 (state dicts loaded into that repository's
models/ggcnn.py and models/ggcnn2.py) and skumra/robotic-grasping's released GR-ConvNet3 (a whole
pickled module, loaded with that repository on sys.path). Each network is run exactly as its
project's evaluation script runs it (dougsm: eval_ggcnn.py --iou-eval, depth only, 300 x 300, no
augmentation; skumra: evaluate.py --iou-eval, RGB-D, 224 x 224, no augmentation), through the
projects' own dataset class, post_process_output, detect_grasps and calculate_iou_match, imported
from the checkouts given on the command line; nothing of their logic is copied here. The only
patch is a shim restoring np.int and np.float (removed in numpy 1.24) that their grasp.py uses.

Both dataset classes glob <root>/*/pcd*cpos.txt and derive d.tiff and r.png from those names, so
the data folder is offered to them as the only sub-folder of a temporary root.

  /usr/bin/python3 benchmarks/peer/authors_parity.py --ggcnn-repo /tmp/dougsm \\
      --grconvnet-repo /tmp/skumra_full [--data ../shared/data/cornell_real/01]
      [--out tests/fixtures/authors] [--nets ggcnn,ggcnn2,grconvnet3]
      [--maps-images pcd0117]

Writes, per network: <net>_results.json (every image: the authors' success, top grasp in the
cropped network-input frame, the crop, their max IoU and their ground truth in that frame) and
<net>_maps.safetensors (for the --maps-images: the input tensor and the post-processed Q, angle
and width maps; float32, written with tests/fixtures/safetensors_writer). The default image is
pcd0117, where all three networks succeed with an oblique grasp (about -60 degrees) among eight
ground-truth rectangles; each image costs about 1.4 MB per network.
Needs Debian's python3-torch, numpy, scipy, scikit-image, imageio and OpenCV; runs in minutes on
one thread.
"""
import argparse
import datetime
import hashlib
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "fixtures"))
from safetensors_writer import save  # noqa: E402
sys.path.pop(0)  # tests/fixtures/models must not shadow dougsm's models package

PRETRAINED = os.path.join(os.path.dirname(ROOT), "shared", "data", "pretrained")
NETS = {
    "ggcnn": {"project": "dougsm/ggcnn", "size": 300, "module": "models.ggcnn", "cls": "GGCNN",
              "weights": "dougsm_ggcnn/ggcnn_epoch_23_cornell_statedict.pt"},
    "ggcnn2": {"project": "dougsm/ggcnn", "size": 300, "module": "models.ggcnn2", "cls": "GGCNN2",
               "weights": "dougsm_ggcnn/ggcnn2_epoch_50_cornell_statedict.pt"},
    "grconvnet3": {"project": "skumra/robotic-grasping", "size": 224, "module": None, "cls": None,
                   "weights": "skumra_grconvnet/"
                              "cornell-randsplit-rgbd-grconvnet3-drop1-ch16_epoch_30_iou_0.97"},
}
# The authors' files whose behaviour the fixtures record (hashed into the metadata).
SOURCES = {
    "dougsm/ggcnn": ["eval_ggcnn.py", "models/common.py", "utils/data/cornell_data.py",
                     "utils/data/grasp_data.py", "utils/dataset_processing/grasp.py",
                     "utils/dataset_processing/image.py", "utils/dataset_processing/evaluation.py"],
    "skumra/robotic-grasping": ["inference/post_process.py", "inference/models/grconvnet3.py",
                                "utils/data/cornell_data.py", "utils/data/grasp_data.py",
                                "utils/dataset_processing/grasp.py",
                                "utils/dataset_processing/image.py",
                                "utils/dataset_processing/evaluation.py"],
}
AUTHOR_PACKAGES = ("utils", "models", "inference")
FRAME = ("row/col are pixel indices of the network-input (cropped) frame, as the authors' "
         "detect_grasps returns them; in the original 640x480 image they are row + crop.top, "
         "col + crop.left (scale 1: the crop is size x size and the authors' resize to "
         "size x size is then a no-op); angle (radians, counter-clockwise on screen, GGCNN's "
         "convention), length (opening along the grasp axis, pixels) and width (= length / 2, "
         "jaw size) are unchanged by that translation")
CROP = ("the authors' _get_crop_attrs: each vertex of the image's cpos.txt rounded to int "
        "(Python round, half to even; rectangles with a NaN dropped), centre = their mean cast "
        "to int (truncation), left = max(0, min(centre_col - size // 2, 640 - size)), "
        "top = max(0, min(centre_row - size // 2, 480 - size)); the crop is "
        "[top, top + size) x [left, left + size) of the original image, no rotation, no zoom, "
        "no resize")


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def repo_commit(path, given):
    if given:
        return given
    try:
        return subprocess.run(["git", "-C", path, "rev-parse", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown (not a git checkout; pass --ggcnn-commit / --grconvnet-commit)"


def use_repo(path):
    """Puts one authors' checkout first on sys.path, forgetting the other's same-named packages."""
    for name in list(sys.modules):
        if name.split(".")[0] in AUTHOR_PACKAGES:
            del sys.modules[name]
    previous = getattr(use_repo, "current", None)
    if previous in sys.path:
        sys.path.remove(previous)
    sys.path.insert(0, path)
    use_repo.current = path


def load_network(name, spec, torch):
    weights = os.path.join(PRETRAINED, spec["weights"])
    if spec["module"]:  # dougsm: a state dict for the repository's model class
        module = __import__(spec["module"], fromlist=[spec["cls"]])
        net = getattr(module, spec["cls"])()
        net.load_state_dict(torch.load(weights, map_location="cpu"))
        net.eval()  # no layer of GG-CNN or GG-CNN2 depends on the mode; eval_ggcnn.py omits it
    else:  # skumra: torch.save(model) of inference.models.grconvnet3.GenerativeResnet
        net = torch.load(weights, map_location="cpu")
        # evaluate.py never calls net.eval(): the module is used as pickled, which train_network.py
        # saved right after validate() had put it in eval mode. Checked, not changed.
        if any(m.training for m in net.modules()):
            raise SystemExit(name + ": the pickled module is in training mode")
    return net, weights


def make_dataset(spec, data_root):
    from utils.data import get_dataset
    Dataset = get_dataset("cornell")
    if spec["project"] == "dougsm/ggcnn":  # as eval_ggcnn.py builds it, but the whole folder
        return Dataset(data_root, start=0.0, end=1.0, ds_rotate=0.0, random_rotate=False,
                       random_zoom=False, include_depth=1, include_rgb=0)
    return Dataset(data_root, output_size=spec["size"], ds_rotate=0.0, random_rotate=False,
                   random_zoom=False, include_depth=1, include_rgb=1)  # as evaluate.py


def run_network(name, spec, repo, commit, data_root, maps_images, out_dir, common, torch):
    use_repo(repo)
    from utils.dataset_processing import evaluation, grasp
    if spec["project"] == "dougsm/ggcnn":
        from models.common import post_process_output
        iou_kwargs = {}
    else:
        from inference.post_process import post_process_output
        iou_kwargs = {"threshold": 0.25}  # evaluate.py's --iou-threshold default
    net, weights = load_network(name, spec, torch)
    dataset = make_dataset(spec, data_root)
    loader = torch.utils.data.DataLoader(dataset, batch_size=1, shuffle=False, num_workers=0)
    images, tensors, maps_meta = [], {}, {}
    with torch.no_grad():
        for x, y, didx, rot, zoom in loader:
            # The DataLoader batches didx, rot and zoom into tensors, which numpy >= 1.24 no
            # longer turns into the rotation matrix of their get_gtbb: pass the numbers.
            index, rot, zoom = int(didx), float(rot), float(zoom)
            image_id = os.path.basename(dataset.grasp_files[index])[: -len("cpos.txt")]
            lossd = net.compute_loss(x, y)
            pred = lossd["pred"]
            q_img, ang_img, width_img = post_process_output(pred["pos"], pred["cos"],
                                                            pred["sin"], pred["width"])
            gt = dataset.get_gtbb(index, rot, zoom)
            success = evaluation.calculate_iou_match(q_img, ang_img, gt, no_grasps=1,
                                                     grasp_width=width_img, **iou_kwargs)
            grasps = grasp.detect_grasps(q_img, ang_img, width_img=width_img, no_grasps=1)
            centre, left, top = dataset._get_crop_attrs(index)
            top_grasp, max_iou = None, None
            if grasps:
                g = grasps[0]
                row, col = (int(v) for v in g.center)
                top_grasp = {"row": row, "col": col, "angle": float(g.angle),
                             "length": float(g.length), "width": float(g.width),
                             "quality": float(q_img[row, col])}
                max_iou = float(g.max_iou(gt))
            images.append({
                "id": image_id, "success": bool(success), "grasp": top_grasp, "max_iou": max_iou,
                "crop": {"centre_row": int(centre[0]), "centre_col": int(centre[1]),
                         "top": int(top), "left": int(left), "size": spec["size"]},
                "ground_truth": [[[int(v) for v in p] for p in r.points] for r in gt],
            })
            if image_id in maps_images:
                for key, value in (("input", x), ("q", q_img), ("angle", ang_img),
                                   ("width", width_img)):
                    tensors[image_id + "/" + key] = value
                maps_meta[image_id] = {"crop": images[-1]["crop"], "grasp": top_grasp,
                                       "success": bool(success),
                                       "post_dtype": str(np.asarray(q_img).dtype)}
            print("%s %s %s" % (name, image_id, "ok" if success else "fail"), file=sys.stderr)
    missing = [i for i in maps_images if i not in maps_meta]
    if missing:
        raise SystemExit(name + ": no such image for --maps-images: " + ", ".join(missing))
    successes = sum(i["success"] for i in images)
    files = SOURCES[spec["project"]]
    meta = dict(common)
    meta.update({
        "network": name, "project": spec["project"], "authors_commit": commit,
        "authors_sources_sha256": {f: sha256(os.path.join(repo, f)) for f in files},
        "weights": spec["weights"], "weights_sha256": sha256(weights),
        "input": "depth" if spec["project"] == "dougsm/ggcnn" else "rgbd (depth, R, G, B)",
        "size": spec["size"], "frame": FRAME, "crop": CROP,
        "success": "the authors' calculate_iou_match, top-1 (no_grasps=1): some ground truth "
                   "within pi/6 of the grasp's angle with rasterised IoU > 0.25, in the crop frame",
        "max_iou": "the authors' Grasp.max_iou(ground_truth) of the top grasp (null: no grasp)",
        "ground_truth": "the authors' get_gtbb: crop-frame [row, col] int vertices, 4 per rectangle",
    })
    results = dict(meta)
    results.update({"images": len(images), "successes": successes, "per_image": images})
    with open(os.path.join(out_dir, name + "_results.json"), "w") as f:
        json.dump(results, f, indent=1)
        f.write("\n")
    flat = {k: (json.dumps(v) if isinstance(v, (dict, list)) else v) for k, v in meta.items()}
    flat["images"] = json.dumps(maps_meta)
    flat["tensors"] = ("<id>/input [1,C,H,W] as fed to the network; <id>/q, angle, width "
                       "[H,W] after post_process_output (Gaussian sigma 2, 2, 1; width x 150)")
    save(os.path.join(out_dir, name + "_maps.safetensors"),
         {k: np.ascontiguousarray(v.numpy() if hasattr(v, "numpy") else np.asarray(v))
          for k, v in tensors.items()}, flat)
    return successes, len(images)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ggcnn-repo", required=True, help="checkout of dougsm/ggcnn")
    parser.add_argument("--grconvnet-repo", required=True,
                        help="checkout of skumra/robotic-grasping (inference/ and utils/)")
    parser.add_argument("--ggcnn-commit", default="", help="its commit, if not a git checkout")
    parser.add_argument("--grconvnet-commit", default="", help="its commit, if not a git checkout")
    parser.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data",
                                                       "cornell_real", "01"),
                        help="one Cornell folder (pcdNNNNcpos.txt, d.tiff, r.png)")
    parser.add_argument("--out", default=os.path.join(ROOT, "tests", "fixtures", "authors"))
    parser.add_argument("--nets", default=",".join(NETS), help="comma-separated subset")
    parser.add_argument("--maps-images", default="pcd0117",
                        help="images whose maps are stored (comma-separated ids)")
    args = parser.parse_args()

    os.environ.setdefault("MPLBACKEND", "Agg")  # the authors' evaluation.py imports pyplot
    # The authors' grasp.py uses np.int and np.float, removed in numpy 1.24.
    np.int = int
    np.float = float
    import torch
    torch.set_num_threads(1)

    nets = [n for n in args.nets.split(",") if n]
    for n in nets:
        if n not in NETS:
            parser.error("unknown network " + n)
    maps_images = [i for i in args.maps_images.split(",") if i]
    data = os.path.abspath(args.data)
    os.makedirs(args.out, exist_ok=True)
    repos = {"dougsm/ggcnn": os.path.abspath(args.ggcnn_repo),
             "skumra/robotic-grasping": os.path.abspath(args.grconvnet_repo)}
    commits = {"dougsm/ggcnn": repo_commit(repos["dougsm/ggcnn"], args.ggcnn_commit),
               "skumra/robotic-grasping": repo_commit(repos["skumra/robotic-grasping"],
                                                      args.grconvnet_commit)}
    import cv2
    import imageio
    import scipy
    import skimage
    common = {
        "generator": "benchmarks/peer/authors_parity.py",
        "command": " ".join([os.path.basename(sys.executable)] + sys.argv),
        "date": datetime.date.today().isoformat(),
        "data": os.path.relpath(data, ROOT),
        "versions": {"python": sys.version.split()[0], "torch": torch.__version__,
                     "numpy": np.__version__, "scipy": scipy.__version__,
                     "scikit-image": skimage.__version__, "imageio": imageio.__version__,
                     "opencv": cv2.__version__},
        "patch": "np.int = int and np.float = float before importing the authors' code",
    }
    summary = {}
    with tempfile.TemporaryDirectory() as root:
        # Their CornellDataset globs <root>/*/pcd*cpos.txt: offer the one folder alone.
        os.symlink(data, os.path.join(root, os.path.basename(data.rstrip("/"))))
        for name in nets:
            spec = NETS[name]
            summary[name] = run_network(name, spec, repos[spec["project"]],
                                        commits[spec["project"]], root, maps_images, args.out,
                                        common, torch)
    for name, (ok, n) in summary.items():
        print("%s: %d/%d" % (name, ok, n))


if __name__ == "__main__":
    main()
