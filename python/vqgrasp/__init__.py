"""vqgrasp: grasp detection (GGCNN, GGCNN2, GR-ConvNet3, RGGCNN, RGGCNN2), training and Baxter
kinematics from numpy arrays, over the C++ library (no PyTorch needed).

Detect::

    import vqgrasp
    model = vqgrasp.load("runs/rggcnn2/best.safetensors")
    best = model.detect(vqgrasp.read_image("pcd0100r.png"))[0]   # a Grasp
    best.as_dict()     # {'center': [x, y], 'angle': ..., 'opening': ..., 'quality': ...}

Images are numpy arrays: RGB uint8 (H, W, 3) and depth float32 (H, W) in metres, any strides.
The library's errors arrive as ValueError (bad arguments) and OSError (files), with its
messages; every computation releases the GIL, so threads detect side by side.

Contents: load / Model (predict, detect) / Detection / Grasp; Dataset, CornellDataset,
JacquardDataset / Sample; evaluate / Evaluation; train / Epoch / TrainingResult;
import_checkpoint, export_onnx; plan_grasp / GraspPlan; Baxter (fk, ik); read_image,
read_depth, write_png; default_dataset, make_synthetic_dataset; set_threads, threads,
bf16_available.
The command-line tools (predict_grasp, evaluate_iou, train_rggcnn2, plan_grasp, ...) compute
the same results: docs/python.md.
"""

from ._vqgrasp import (  # noqa: F401  (the public API)
    Baxter,
    Dataset,
    Detection,
    Epoch,
    Evaluation,
    Grasp,
    GraspPlan,
    Model,
    Sample,
    TrainingResult,
    __version__,
    bf16_available,
    default_dataset,
    evaluate,
    export_onnx,
    import_checkpoint,
    load,
    make_synthetic_dataset,
    plan_grasp,
    read_depth,
    read_image,
    set_threads,
    threads,
    train,
    write_png,
)


class CornellDataset(Dataset):
    """A Cornell grasping folder (pcdNNNNr.png, cpos.txt, cneg.txt, d.tiff, in DIR or its
    two-digit subfolders); without a folder, the built-in synthetic set in Cornell's layout."""

    def __init__(self, folder=None):
        super().__init__(default_dataset() if folder is None else folder, kind="cornell")


class JacquardDataset(Dataset):
    """A Jacquard folder (one subfolder an object: <n>_<object>_RGB.png, _grasps.txt, depth);
    ``depth`` chooses the 'perfect' (rendered) or 'stereo' depth image."""

    def __init__(self, folder, depth="perfect"):
        super().__init__(folder, kind="jacquard", jacquard_depth=depth)


__all__ = [
    "Baxter", "CornellDataset", "Dataset", "Detection", "Epoch", "Evaluation", "Grasp",
    "GraspPlan", "JacquardDataset", "Model", "Sample", "TrainingResult", "bf16_available", "default_dataset",
    "evaluate", "export_onnx", "import_checkpoint", "load", "make_synthetic_dataset",
    "plan_grasp", "read_depth", "read_image", "set_threads", "threads", "train", "write_png",
]
