"""The peer of vqgrasp_bench: the same workloads in PyTorch (Debian's python3-torch), same
architectures, batch, input size and thread count. Prints one JSON object on stdout. `detect` is
GraspDetector's pipeline written in torch: the 300-pixel window cut from the middle of a 640x480
8-bit image, scaled to [0, 1] less its mean, resized to --size, the network, GGCNN's
post-processing (angle from cos and sin, width times 150, Gaussian filters of sigma 2, 2 and 1
with edge replication, as scikit-image's) and the best local maximum of Q (20 pixels apart,
above 0.2). `predict` is the same with the image read from a PNG file every call (--image; PIL),
as vqgrasp_bench's predict reads its file with OpenCV.

  /usr/bin/python3 benchmarks/peer/pytorch_workloads.py --model ggcnn2 --workload inference \
      --batch 1 --size 300 --threads 2 --repetitions 20 [--precision bf16]

--precision bf16 runs inference and the training step's forward and loss under CPU autocast to
bfloat16 (PyTorch's mixed precision: convolutions in bf16 on oneDNN, fp32 weights and Adam),
as vqgrasp's --precision bf16 runs its convolutions.

Peak memory is that of this whole Python process (interpreter and torch included).
"""
import argparse
import contextlib
import json
import os
import resource
import statistics
import tempfile
import time

import numpy as np

import torch
import torch.nn as nn
import torch.nn.functional as F
from PIL import Image


class GGCNN(nn.Module):
    def __init__(self, channels=3):
        super().__init__()
        self.body = nn.Sequential(
            nn.Conv2d(channels, 32, 9, stride=3, padding=3), nn.ReLU(),
            nn.Conv2d(32, 16, 5, stride=2, padding=2), nn.ReLU(),
            nn.Conv2d(16, 8, 3, stride=2, padding=1), nn.ReLU(),
            nn.ConvTranspose2d(8, 8, 3, stride=2, padding=1, output_padding=1), nn.ReLU(),
            nn.ConvTranspose2d(8, 16, 5, stride=2, padding=2, output_padding=1), nn.ReLU(),
            nn.ConvTranspose2d(16, 32, 9, stride=3, padding=3, output_padding=1), nn.ReLU())
        self.heads = nn.ModuleList(nn.Conv2d(32, 1, 2) for _ in range(4))

    def forward(self, x):
        x = self.body(x)
        return [h(x) for h in self.heads]


class GGCNN2(nn.Module):
    def __init__(self, channels=3):
        super().__init__()
        up = lambda: nn.UpsamplingBilinear2d(scale_factor=2)
        self.body = nn.Sequential(
            nn.Conv2d(channels, 16, 11, padding=5), nn.ReLU(),
            nn.Conv2d(16, 16, 5, padding=2), nn.ReLU(), nn.MaxPool2d(2),
            nn.Conv2d(16, 16, 5, padding=2), nn.ReLU(),
            nn.Conv2d(16, 16, 5, padding=2), nn.ReLU(), nn.MaxPool2d(2),
            nn.Conv2d(16, 32, 5, dilation=2, padding=4), nn.ReLU(),
            nn.Conv2d(32, 32, 5, dilation=4, padding=8), nn.ReLU(), up(),
            nn.Conv2d(32, 16, 3, padding=1), nn.ReLU(), up(),
            nn.Conv2d(16, 16, 3, padding=1), nn.ReLU())
        self.heads = nn.ModuleList(nn.Conv2d(16, 1, 1) for _ in range(4))

    def forward(self, x):
        x = self.body(x)
        return [h(x) for h in self.heads]


class Residual(nn.Module):
    def __init__(self, channels=128, hidden=32):
        super().__init__()
        self.block = nn.Sequential(nn.ReLU(), nn.Conv2d(channels, hidden, 3, padding=1, bias=False),
                                   nn.ReLU(), nn.Conv2d(hidden, channels, 1, bias=False))

    def forward(self, x):
        return x + self.block(x)


class VQVAE(nn.Module):
    def __init__(self, codes=512, dim=64, beta=0.25):
        super().__init__()
        self.encoder = nn.Sequential(
            nn.Conv2d(3, 64, 4, stride=2, padding=1), nn.ReLU(),
            nn.Conv2d(64, 128, 4, stride=2, padding=1), nn.ReLU(),
            nn.Conv2d(128, 128, 3, padding=1), Residual(), Residual(), nn.ReLU())
        self.pre_quantization = nn.Conv2d(128, dim, 1)
        self.codebook = nn.Embedding(codes, dim)
        self.codebook.weight.data.uniform_(-1 / codes, 1 / codes)
        self.decoder = nn.Sequential(
            nn.Conv2d(dim, 128, 3, padding=1), Residual(), Residual(), nn.ReLU(),
            nn.ConvTranspose2d(128, 64, 4, stride=2, padding=1), nn.ReLU(),
            nn.ConvTranspose2d(64, 3, 4, stride=2, padding=1))
        self.beta = beta

    def quantize(self, z):
        flat = z.permute(0, 2, 3, 1).reshape(-1, z.shape[1])
        e = self.codebook.weight
        distances = (flat ** 2).sum(1, keepdim=True) - 2 * flat @ e.t() + (e ** 2).sum(1)
        q = e[distances.argmin(1)].view(z.shape[0], z.shape[2], z.shape[3], -1).permute(0, 3, 1, 2)
        loss = F.mse_loss(q, z.detach()) + self.beta * F.mse_loss(z, q.detach())
        return z + (q - z).detach(), loss

    def forward(self, x):
        q, loss = self.quantize(self.pre_quantization(self.encoder(x)))
        return self.decoder(q), loss


class RGGCNN2(nn.Module):
    """Phase 2: frozen VQ-VAE encoder and codebook, a trained decoder feeding GGCNN2."""

    def __init__(self):
        super().__init__()
        self.vqvae = VQVAE()
        self.grasp = GGCNN2(3)
        for module in (self.vqvae.encoder, self.vqvae.pre_quantization, self.vqvae.codebook):
            for p in module.parameters():
                p.requires_grad_(False)

    def forward(self, x):
        with torch.no_grad():
            q, _ = self.vqvae.quantize(self.vqvae.pre_quantization(self.vqvae.encoder(x)))
        return self.grasp(self.vqvae.decoder(q))


def gaussian(image, sigma):
    """scikit-image's gaussian(mode="nearest", truncate=4) of one [H, W] map, separably."""
    radius = int(4 * sigma + 0.5)
    t = torch.arange(-radius, radius + 1, dtype=torch.float32)
    kernel = torch.exp(-0.5 * (t / sigma) ** 2)
    kernel /= kernel.sum()
    x = image[None, None]
    x = F.conv2d(F.pad(x, (radius, radius, 0, 0), mode="replicate"), kernel.view(1, 1, 1, -1))
    x = F.conv2d(F.pad(x, (0, 0, radius, radius), mode="replicate"), kernel.view(1, 1, -1, 1))
    return x[0, 0]


def best_peak(q, min_distance=20, threshold=0.2):
    """The highest local maximum of q above threshold (row, column), or None."""
    window = F.max_pool2d(q[None, None], 2 * min_distance + 1, stride=1, padding=min_distance)
    mask = (q == window[0, 0]) & (q > threshold)
    if not bool(mask.any()):
        return None
    return mask.nonzero()[q[mask].argmax()]


def detect(model, image, size):
    """One detection on an 8-bit [H, W, 3] image: the best grasp's centre, angle and width."""
    h, w = image.shape[:2]
    top, left = (h - 300) // 2, (w - 300) // 2
    x = image[top:top + 300, left:left + 300].permute(2, 0, 1).float() / 255.0
    x = (x - x.mean())[None]
    if size != 300:
        x = F.interpolate(x, size=(size, size), mode="bilinear", align_corners=False)
    with torch.no_grad():
        q, cos, sin, width = (o[0, 0] for o in model(x))
        q = gaussian(q, 2.0)
        angle = gaussian(torch.atan2(sin, cos) / 2.0, 2.0)
        width = gaussian(width * 150.0, 1.0)
        peak = best_peak(q)
        return None if peak is None else (peak, angle[tuple(peak)], width[tuple(peak)])


def grasp_loss(outputs, targets):
    return sum(F.mse_loss(o, t) for o, t in zip(outputs, targets))


def make(model_name):
    return {"ggcnn": GGCNN, "ggcnn2": GGCNN2, "vqvae": VQVAE, "rggcnn2": RGGCNN2}[model_name]()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--model", required=True, choices=["ggcnn", "ggcnn2", "vqvae", "rggcnn2"])
    parser.add_argument("--workload", required=True,
                        choices=["inference", "train_step", "detect", "predict"])
    parser.add_argument("--image", help="predict's PNG (default: a random 640x480 image)")
    parser.add_argument("--batch", type=int, default=1)
    parser.add_argument("--size", type=int, default=300)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--repetitions", type=int, default=20)
    parser.add_argument("--warmup", type=int, default=2)
    parser.add_argument("--precision", choices=["fp32", "bf16"], default="fp32")
    args = parser.parse_args()
    if args.precision == "bf16" and args.workload in ("detect", "predict"):
        parser.error("--precision bf16 is for the inference and train_step workloads")

    def mixed():
        return (torch.autocast("cpu", dtype=torch.bfloat16) if args.precision == "bf16"
                else contextlib.nullcontext())
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    model = make(args.model)
    x = torch.rand(args.batch, 3, args.size, args.size) - 0.5
    if args.workload == "detect":
        model.eval()
        image = torch.randint(0, 256, (480, 640, 3), dtype=torch.uint8)

        def step():
            detect(model, image, args.size)
    elif args.workload == "predict":
        model.eval()
        path = args.image
        if path is None:
            path = os.path.join(tempfile.mkdtemp(), "scene.png")
            Image.fromarray(torch.randint(0, 256, (480, 640, 3), dtype=torch.uint8).numpy()).save(path)

        def step():
            rgb = torch.from_numpy(np.asarray(Image.open(path).convert("RGB")))
            detect(model, rgb, args.size)
    elif args.workload == "inference":
        model.eval()

        def step():
            with torch.no_grad(), mixed():
                model(x)
    else:
        model.train()
        optimiser = torch.optim.Adam([p for p in model.parameters() if p.requires_grad], lr=1e-3)
        targets = [torch.rand(args.batch, 1, args.size, args.size) for _ in range(4)]

        def step():
            optimiser.zero_grad()
            with mixed():
                if args.model == "vqvae":
                    reconstruction, vq_loss = model(x)
                    loss = F.mse_loss(reconstruction.float(), x) + vq_loss.float()
                else:
                    loss = grasp_loss([o.float() for o in model(x)], targets)
            loss.backward()
            optimiser.step()

    for _ in range(args.warmup):
        step()
    times = []
    for _ in range(args.repetitions):
        start = time.perf_counter()
        step()
        times.append((time.perf_counter() - start) * 1000.0 / args.batch)
    print(json.dumps({
        "model": args.model, "workload": args.workload, "batch": args.batch,
        "precision": args.precision,
        "threads": torch.get_num_threads(), "ms_per_image_min": min(times),
        "ms_per_image_median": statistics.median(times), "runs_ms": times,
        "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "torch": torch.__version__,
        "config": torch.__config__.show(), "parallel": torch.__config__.parallel_info()}))


if __name__ == "__main__":
    main()
