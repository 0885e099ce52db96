"""Time to accuracy, PyTorch side: trains GGCNN2 in PyTorch (Debian's python3-torch) under the
protocol of vqgrasp's

  train_rggcnn2 --model ggcnn2 --data ../shared/data/cornell_real/01 --split all --augment \
      --epochs 40 --batches-per-epoch 30 --json

on the SAME labelled and validation images (read from that run's JSON summary, --summary), scores
the validation images after every epoch with the Cornell metric and prints one JSON object on
stdout: per-epoch loss, validation accuracy and wall time (seconds: the whole epoch, validation
included; train_seconds: its training part, waits for the loader included; step_seconds: forward,
backward and Adam alone), and the cumulative seconds at the first epoch whose accuracy reaches
--target (default 0.55).

  /usr/bin/python3 benchmarks/peer/pytorch_training.py --data /work/shared/data/cornell_real/01 \
      --summary run.json [--epochs 40] [--batches-per-epoch 30] [--threads 2] [--stop-at-target]
  /usr/bin/python3 benchmarks/peer/pytorch_training.py --self-test

The protocol, and the vqgrasp source each part mirrors (numpy, torch, PIL and the standard
library only):
- files: pcdNNNNr.png and pcdNNNNcpos.txt in DIR (or its two-digit subfolders); rectangles are
  four "x y" lines, a rectangle with a NaN coordinate is dropped (data/cornell.cpp,
  data/rectangle_file.cpp). The image is re-read from disk for every use (data/sample.cpp).
- model: GGCNN2 of pytorch_workloads.py (bilinear upsampling, the RGGCNN2 paper's variant and
  vqgrasp's default), heads without activation; every conv weight Xavier-uniform (gain 1), bias
  U(+-1/sqrt(fan_in)) (models/ggcnn2.cpp, models/model.cpp, nn/init.cpp). Torch's default weight
  init (kaiming_uniform a=sqrt(5)) differs, so it is replaced.
- sample (data/sample_prep.cpp, data/crop.cpp, grasp/affine.cpp): one affine map, source ->
  network pixels = resize o zoom o crop o rotate: a random quarter turn about the rounded mean
  centre of the grasps, a --crop window centred there (start lround(c - crop/2), clamped to the
  image), a zoom U[zoom_min, 1) about the window centre ((crop-1)/2), a resize to --size (pixel
  centres at integers). The image is warped with OpenCV 4.6's warpAffine INTER_LINEAR and
  BORDER_REFLECT_101 arithmetic, emulated exactly here (1/32-pixel fixed-point coordinates, 15-bit
  weights, rounding to 8 bits).
- input (data/inputs.cpp): RGB planes, x / 255 minus the mean over all three channels.
- targets (grasp/target_maps.cpp, grasp/rectangle.cpp): each transformed positive, in file order
  (later ones overwrite), fills the integer pixels inside its middle third (opening / 3, same jaw)
  with Q = 1, angle = the rectangle's angle, width = its opening; network targets Q, cos 2a,
  sin 2a, clamp(width / 150, 0, 1) (cos is 1 outside rectangles).
- loss (train/losses.cpp): the sum of four mean-reduced MSEs (pos, cos, sin, width).
- loop (train/two_phase.cpp, data/loader.cpp): phase 2 only (GGCNN2 has no phase 1); Adam
  (lr 1e-3, betas 0.9/0.999, eps 1e-8, no decay, constant lr); an epoch is --batches-per-epoch
  batches of --batch drawn from successive fresh shuffles of the labelled images, each sample with
  its own rotation and zoom; batches prepared ahead by --workers threads (4 ahead), as vqgrasp's
  loader. An epoch's seconds run from its start to the end of its validation (EpochRecord
  seconds); images/s counts the training steps alone.
- validation (detect/detector.cpp, grasp/post_process.cpp, grasp/detect.cpp): each validation
  image cropped (no rotation, no zoom) about its grasps' mean centre, resized to --size, the
  network, angle = atan2(sin, cos) / 2, width x 150, Gaussian filters sigma 2 (Q), 2 (angle),
  1 (width), truncated at 4 sigma, edges replicated; the top-1 local maximum of Q (41x41 window,
  > 0.2, not within 20 px of the border); the grasp mapped back to the source image (centre by the
  inverse map, angle plus the map's turn, opening = width x scale, jaw = opening / 2).
- metric (grasp/metric.cpp, grasp/iou.cpp, detect/evaluation.cpp): correct when some true
  rectangle within 30 degrees (angles folded modulo 180) has exact polygon IoU > 0.25
  (Sutherland-Hodgman clipping, shoelace area); accuracy = successes / validation images.
What cannot be the same: the random streams (vqgrasp's generator is not numpy's), so the
shuffles, rotations, zooms and initial weights are equal in distribution only.
"""
import argparse
import json
import math
import os
import re
import resource
import sys
import time
from collections import deque
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F
from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pytorch_workloads import GGCNN2  # noqa: E402

PI = math.pi
WIDTH_SCALE = 150.0  # grasp::kDefaultWidthScale
MAX_ANGLE = PI / 6  # grasp::MetricOptions
MIN_IOU = 0.25
PEAK_DISTANCE = 20  # grasp::PeakOptions
PEAK_THRESHOLD = 0.2
PREFETCH = 4  # data::LoaderOptions::prefetch


class DataError(Exception):
    pass


# ---------------------------------------------------------------- geometry (grasp/rectangle.cpp)

def fold_angle(angle):
    """Into [-pi/2, pi/2)."""
    r = math.fmod(angle + PI / 2, PI)
    if r < 0:
        r += PI
    if r >= PI:
        r = 0.0
    return r - PI / 2


def norm(dx, dy):
    return math.sqrt(dx * dx + dy * dy)


def centre(c):
    sx = sy = 0.0
    for x, y in c:
        sx += x
        sy += y
    return sx * 0.25, sy * 0.25


def rect_angle(c):
    return fold_angle(math.atan2(-(c[1][1] - c[0][1]), c[1][0] - c[0][0]))


def rect_opening(c):
    return norm(c[1][0] - c[0][0], c[1][1] - c[0][1])


def rect_jaw(c):
    return norm(c[2][0] - c[1][0], c[2][1] - c[1][1])


def cross(ax, ay, bx, by):
    return ax * by - ay * bx


def signed_area(poly):
    twice = 0.0
    n = len(poly)
    for i in range(n):
        (ax, ay), (bx, by) = poly[i], poly[(i + 1) % n]
        twice += cross(ax, ay, bx, by)
    return twice / 2


def rect_area(c):
    return abs(signed_area(c))


def grasp_rectangle(cx, cy, angle, opening, jaw):
    """Grasp::as_rectangle: corner 0 -> 1 along the opening."""
    xo, yo = math.cos(angle), math.sin(angle)
    l, w = opening / 2, jaw / 2
    return [(cx - l * xo - w * yo, cy + l * yo - w * xo),
            (cx + l * xo - w * yo, cy - l * yo - w * xo),
            (cx + l * xo + w * yo, cy - l * yo + w * xo),
            (cx - l * xo + w * yo, cy + l * yo + w * xo)]


def middle_third(c):
    cx, cy = centre(c)
    return grasp_rectangle(cx, cy, rect_angle(c), rect_opening(c) / 3, rect_jaw(c))


def mean_centre(rects):
    sx = sy = 0.0
    for r in rects:
        x, y = centre(r)
        sx += x
        sy += y
    k = 1.0 / len(rects)
    return sx * k, sy * k


# ------------------------------------------------------------------ affine maps (grasp/affine.cpp)
# A 2x3 map as a flat tuple (a00, a01, a02, a10, a11, a12): x' = a00 x + a01 y + a02.

def apply_affine(a, x, y):
    return a[0] * x + a[1] * y + a[2], a[3] * x + a[4] * y + a[5]


def transform_rect(a, c):
    return [apply_affine(a, x, y) for x, y in c]


def snap(v):
    r = float(round_half_away(v))
    return r if abs(v - r) < 1e-12 else v


def rotation_about(angle, px, py):
    c, s = snap(math.cos(angle)), snap(math.sin(angle))
    return (c, s, px - c * px - s * py, -s, c, py + s * px - c * py)


def compose(a, b):
    """a after b."""
    return (a[0] * b[0] + a[1] * b[3], a[0] * b[1] + a[1] * b[4], a[0] * b[2] + a[1] * b[5] + a[2],
            a[3] * b[0] + a[4] * b[3], a[3] * b[1] + a[4] * b[4], a[3] * b[2] + a[4] * b[5] + a[5])


def invert_affine(m):
    """cv::invertAffineTransform (also what warpAffine does to its matrix)."""
    d = m[0] * m[4] - m[1] * m[3]
    d = 1.0 / d if d != 0 else 0.0
    a11, a22, a12, a21 = m[4] * d, m[0] * d, -m[1] * d, -m[3] * d
    return (a11, a12, -a11 * m[2] - a12 * m[5], a21, a22, -a21 * m[2] - a22 * m[5])


def round_half_away(v):
    """std::round / std::lround."""
    return math.floor(v + 0.5) if v >= 0 else -math.floor(-v + 0.5)


def crop_transform(cx, cy, width, height, crop, size, turns=0, zoom=1.0):
    """data::CropTransform: source (x, y) -> network pixels."""
    rotate = rotation_about((turns % 4) * PI / 2, float(round_half_away(cx)),
                            float(round_half_away(cy)))

    def start(c, extent):
        return max(0, min(int(round_half_away(c - crop / 2.0)), extent - crop))

    left, top = start(cx, width), start(cy, height)
    window = (1.0, 0.0, float(-left), 0.0, 1.0, float(-top))
    mid = (float(crop) - 1) / 2
    magnify = (1 / zoom, 0.0, mid - mid / zoom, 0.0, 1 / zoom, mid - mid / zoom)
    r = size / float(crop)
    resize = (r, 0.0, 0.5 * r - 0.5, 0.0, r, 0.5 * r - 0.5)
    return compose(resize, compose(magnify, compose(window, rotate)))


# ------------------------------------------- OpenCV 4.6 warpAffine(INTER_LINEAR, REFLECT_101)

def reflect101(p, n):
    if n == 1:
        return np.zeros_like(p)
    p = p.copy()
    while True:
        low, high = p < 0, p >= n
        if not (low.any() or high.any()):
            return p
        p = np.where(low, -p, p)
        p = np.where(p >= n, 2 * n - 2 - p, p)


def warp_affine(image, m, size):
    """cv::warpAffine(image, m, (size, size), INTER_LINEAR, BORDER_REFLECT_101) of a uint8
    [H, W, C] image, with OpenCV's fixed-point arithmetic (AB_BITS 10, INTER_BITS 5, 15-bit
    bilinear weights)."""
    h, w = image.shape[:2]
    inv = invert_affine(m)
    t = np.arange(size, dtype=np.float64)
    adelta = np.rint(inv[0] * t * 1024).astype(np.int64)
    bdelta = np.rint(inv[3] * t * 1024).astype(np.int64)
    x0 = np.rint((inv[1] * t + inv[2]) * 1024).astype(np.int64) + 16
    y0 = np.rint((inv[4] * t + inv[5]) * 1024).astype(np.int64) + 16
    big_x = (x0[:, None] + adelta[None, :]) >> 5
    big_y = (y0[:, None] + bdelta[None, :]) >> 5
    sx, fx = big_x >> 5, big_x & 31
    sy, fy = big_y >> 5, big_y & 31
    xa, xb = reflect101(sx, w), reflect101(sx + 1, w)
    ya, yb = reflect101(sy, h) * w, reflect101(sy + 1, h) * w
    fx, fy = fx.astype(np.int32), fy.astype(np.int32)
    w00 = (32 - fy) * (32 - fx) * 32
    w01 = (32 - fy) * fx * 32
    w10 = fy * (32 - fx) * 32
    w11 = fy * fx * 32
    exact = (fx == 0) & (fy == 0)  # OpenCV's table entry (0, 0) is {32767, 0, 0, 1}
    w00[exact] = 32767
    w11[exact] = 1
    src = image.reshape(h * w, -1).astype(np.int32)  # sums stay below 2^31
    acc = (w00[..., None] * src[ya + xa] + w01[..., None] * src[ya + xb] +
           w10[..., None] * src[yb + xa] + w11[..., None] * src[yb + xb] + 16384) >> 15
    return np.clip(acc, 0, 255).astype(np.uint8).reshape(size, size, -1)


def normalise_rgb(rgb):
    """data::normalise_rgb: [H, W, 3] uint8 -> [3, H, W] float32, / 255 minus the mean."""
    x = rgb.astype(np.float32) * np.float32(1.0 / 255.0)
    means = x.reshape(-1, 3).astype(np.float64).mean(axis=0)
    x -= np.float32((means[0] + means[1] + means[2]) / 3.0)
    return np.ascontiguousarray(x.transpose(2, 0, 1))


# -------------------------------------------------------- target maps (grasp/target_maps.cpp)

def pixels_inside(c, width, height):
    """Integer pixels (rows, cols) whose centres lie in the convex quadrilateral c."""
    xs = [p[0] for p in c]
    ys = [p[1] for p in c]
    bx, by = min(xs), min(ys)
    bw, bh = max(xs) - bx, max(ys) - by
    if not math.isfinite(bx + by + bw + bh):
        return None

    def clamped(v, last):
        return int(min(max(v, -1.0), float(last) + 1.0))

    x0 = max(0, clamped(math.ceil(bx), width - 1))
    y0 = max(0, clamped(math.ceil(by), height - 1))
    x1 = min(width - 1, clamped(math.floor(bx + bw), width - 1))
    y1 = min(height - 1, clamped(math.floor(by + bh), height - 1))
    if x1 < x0 or y1 < y0:
        return None
    gy, gx = np.mgrid[y0:y1 + 1, x0:x1 + 1].astype(np.float64)
    eps = 1e-9 * (1.0 + bw + bh)
    positive = np.zeros(gx.shape, bool)
    negative = np.zeros(gx.shape, bool)
    for i in range(4):
        (ax, ay), (qx, qy) = c[i], c[(i + 1) % 4]
        ex, ey = qx - ax, qy - ay
        side = (ex * (gy - ay) - ey * (gx - ax)) / max(norm(ex, ey), eps)
        positive |= side > eps
        negative |= side < -eps
    inside = ~(positive & negative)
    return gy[inside].astype(np.int64), gx[inside].astype(np.int64)


def draw_targets(positives, size):
    """Network targets [4, size, size]: Q, cos 2a, sin 2a, clamp(width / 150, 0, 1)."""
    quality = np.zeros((size, size), np.float32)
    angle = np.zeros((size, size), np.float32)
    width = np.zeros((size, size), np.float32)
    for r in positives:
        pixels = pixels_inside(middle_third(r), size, size)
        if pixels is None:
            continue
        quality[pixels] = 1.0
        angle[pixels] = np.float32(rect_angle(r))
        width[pixels] = np.float32(rect_opening(r))
    two = np.float32(2) * angle
    scale = np.float32(1.0 / WIDTH_SCALE)
    return np.stack([quality, np.cos(two), np.sin(two), np.clip(width * scale, 0, 1)])


# ------------------------------------------------------------------ post-processing and metric

def gaussian_filter(image, sigma, truncate=4.0):
    """scipy's gaussian_filter(mode='nearest', truncate=4) in double; float32 result."""
    src = image.astype(np.float64)
    radius = int(truncate * sigma + 0.5)
    kernel = [math.exp(-0.5 * i * i / (sigma * sigma)) for i in range(-radius, radius + 1)]
    total = 0.0
    for k in kernel:
        total += k
    kernel = [k / total for k in kernel]
    padded = np.pad(src, ((0, 0), (radius, radius)), mode="edge")
    rows = sum(k * padded[:, i:i + src.shape[1]] for i, k in enumerate(kernel))
    padded = np.pad(rows, ((radius, radius), (0, 0)), mode="edge")
    out = sum(k * padded[i:i + src.shape[0], :] for i, k in enumerate(kernel))
    return out.astype(np.float32)


def post_process(q, cos, sin, width):
    angle = (np.arctan2(sin, cos) / 2.0).astype(np.float32)
    return (gaussian_filter(q, 2.0), gaussian_filter(angle, 2.0),
            gaussian_filter((width * np.float32(WIDTH_SCALE)).astype(np.float32), 1.0))


def best_peak(q):
    """find_peaks with max_peaks 1: the highest (first in row-major order) pixel equal to its
    41x41 window's maximum, above 0.2, at least 20 px from the border; or None."""
    d = PEAK_DISTANCE
    t = torch.from_numpy(np.ascontiguousarray(q))[None, None]
    # The (2d + 1)^2 window maximum (cv::dilate, the border ignored), as two 1-D passes.
    t = F.max_pool2d(t, (1, 2 * d + 1), stride=1, padding=(0, d))
    window = F.max_pool2d(t, (2 * d + 1, 1), stride=1, padding=(d, 0))[0, 0].numpy()
    mask = (q == window) & (q.astype(np.float64) > PEAK_THRESHOLD)
    mask[:d, :] = False
    mask[q.shape[0] - d:, :] = False
    mask[:, :d] = False
    mask[:, q.shape[1] - d:] = False
    if not mask.any():
        return None
    values = np.where(mask, q, -np.inf)
    flat = int(np.argmax(values))
    return flat // q.shape[1], flat % q.shape[1]


def detected_rectangle(maps, to_maps):
    """grasp::detect_grasps (top-1) in source-image coordinates, as a rectangle, or None."""
    quality, angle, width = maps
    peak = best_peak(quality)
    if peak is None:
        return None
    row, col = peak
    a = invert_affine(to_maps)
    scale = math.sqrt(abs(a[0] * a[4] - a[1] * a[3]))
    turn = math.atan2(-a[3], a[0])
    cx, cy = apply_affine(a, float(col), float(row))
    opening = float(width[row, col]) * scale
    return grasp_rectangle(cx, cy, fold_angle(float(angle[row, col]) + turn), opening, opening / 2)


def clip_convex(subject, clip):
    window = clip if signed_area(clip) >= 0 else clip[::-1]
    out = list(subject)
    n = len(window)
    for e in range(n):
        if not out:
            break
        (ax, ay), (bx, by) = window[e], window[(e + 1) % n]
        ex, ey = bx - ax, by - ay
        points, out = out, []
        for i in range(len(points)):
            p, q = points[i], points[(i + 1) % len(points)]
            sp = cross(ex, ey, p[0] - ax, p[1] - ay)
            sq = cross(ex, ey, q[0] - ax, q[1] - ay)
            if sp >= 0:
                out.append(p)
            if (sp >= 0) != (sq >= 0):
                k = sp / (sp - sq)
                out.append((p[0] + (q[0] - p[0]) * k, p[1] + (q[1] - p[1]) * k))
    return out


def iou(a, b):
    """Exact IoU of two convex quadrilaterals (grasp::iou_exact)."""
    clipped = clip_convex(a, b)
    inter = abs(signed_area(clipped)) if clipped else 0.0
    union = rect_area(a) + rect_area(b) - inter
    return min(max(inter / union, 0.0), 1.0) if union > 0 else 0.0


def angle_difference(a, b):
    return abs(fold_angle(a - b))


def correct(prediction, truths):
    """grasp::match_grasp: best IoU over truths within 30 degrees > 0.25."""
    best = 0.0
    for truth in truths:
        if angle_difference(rect_angle(prediction), rect_angle(truth)) <= MAX_ANGLE:
            best = max(best, iou(prediction, truth))
    return best > MIN_IOU, best


# ----------------------------------------------------------------------------------- data

class Sample:
    def __init__(self, name, rgb, positives, dropped):
        self.name, self.rgb, self.positives, self.dropped = name, rgb, positives, dropped


def read_rectangles(path):
    """data::read_rectangle_file: four 'x y' lines a rectangle; rectangles with NaN dropped."""
    try:
        with open(path, "rb") as f:
            text = f.read().decode("utf-8", errors="replace")
    except OSError as e:
        raise DataError(f"{path}: cannot read file ({e.strerror})")
    rects, corners, has_nan, first, dropped = [], [], False, 0, 0
    for number, line in enumerate(text.split("\n"), 1):
        tokens = line.split()
        if not tokens:
            continue
        if len(tokens) != 2:
            raise DataError(f"{path}:{number}: expected two numbers \"x y\", found "
                            f"{len(tokens)} tokens")
        xy = []
        for token in tokens:
            try:
                if "_" in token:
                    raise ValueError
                v = float(token)
            except ValueError:
                raise DataError(f"{path}:{number}: not a number: \"{token}\"")
            if math.isinf(v):
                raise DataError(f"{path}:{number}: not a number: \"{token}\"")
            if abs(v) > 1e6:
                raise DataError(f"{path}:{number}: coordinate {token} is no pixel position")
            xy.append(v)
        if not corners:
            first = number
        has_nan = has_nan or math.isnan(xy[0]) or math.isnan(xy[1])
        corners.append((xy[0], xy[1]))
        if len(corners) == 4:
            if has_nan:
                dropped += 1
            else:
                rects.append(corners)
            corners, has_nan = [], False
    if corners:
        raise DataError(f"{path}:{first}: rectangle started here has {len(corners)} of 4 corner "
                        "lines")
    return rects, dropped


def scan_folder(data_dir):
    """name -> {kind: path} over DIR and its two-digit subfolders (data/cornell.cpp)."""
    if not os.path.isdir(data_dir):
        raise DataError(f"{data_dir}: not a folder")
    pattern = re.compile(r"pcd(\d+)(r\.png|cpos\.txt|cneg\.txt|d\.tiff|\.txt)")
    found = {}
    folders = [data_dir] + sorted(
        os.path.join(data_dir, d) for d in os.listdir(data_dir)
        if len(d) == 2 and d.isdigit() and os.path.isdir(os.path.join(data_dir, d)))
    for folder in folders:
        for entry in sorted(os.listdir(folder)):
            m = pattern.fullmatch(entry)
            if m and os.path.isfile(os.path.join(folder, entry)):
                found.setdefault("pcd" + m.group(1), {})[m.group(2)] = os.path.join(folder, entry)
    return found


def load_samples(data_dir, names, summary_path, what):
    found = scan_folder(data_dir)
    samples = []
    for name in names:
        if name not in found:
            raise DataError(f"{summary_path}: {what} image '{name}' is not in {data_dir} "
                            f"(no {name}r.png or {name}cpos.txt there)")
        files = found[name]
        base = os.path.dirname(next(iter(files.values())))
        if "r.png" not in files:
            raise DataError(f"{os.path.join(base, name + 'r.png')}: missing image of {what} "
                            f"sample {name}")
        if "cpos.txt" not in files:
            raise DataError(f"{os.path.join(base, name + 'cpos.txt')}: missing rectangle file of "
                            f"{what} sample {name}")
        rects, dropped = read_rectangles(files["cpos.txt"])
        samples.append(Sample(name, files["r.png"], rects, dropped))
    return samples


def load_image(path):
    try:
        with Image.open(path) as im:
            return np.asarray(im.convert("RGB"))
    except (OSError, ValueError) as e:
        raise DataError(f"{path}: cannot read image ({e})")


def frame(sample, image, crop, size, turns=0, zoom=1.0):
    h, w = image.shape[:2]
    if sample.positives:
        cx, cy = mean_centre(sample.positives)
    else:
        cx, cy = (w - 1) / 2.0, (h - 1) / 2.0
    return crop_transform(cx, cy, w, h, crop, size, turns, zoom)


def prepare_training_sample(sample, args, rng):
    """data::prepare_sample for a labelled sample: input [3, S, S] and targets [4, S, S]."""
    image = load_image(sample.rgb)
    turns = int(rng.integers(4)) if args.augment else 0
    zoom = args.zoom_min + (1.0 - args.zoom_min) * float(rng.random()) if args.augment else 1.0
    m = frame(sample, image, args.crop, args.size, turns, zoom)
    x = normalise_rgb(warp_affine(image, m, args.size))
    return x, draw_targets([transform_rect(m, r) for r in sample.positives], args.size)


def make_batch(samples, members, args, epoch, first_position):
    xs, ts = [], []
    for k, index in enumerate(members):
        rng = np.random.default_rng([args.seed, 3, epoch, first_position + k])
        x, t = prepare_training_sample(samples[index], args, rng)
        xs.append(x)
        ts.append(t)
    return torch.from_numpy(np.stack(xs)), torch.from_numpy(np.stack(ts))


def epoch_order(count, args, epoch):
    """Successive fresh shuffles of the labelled images, cut to batches x batch (loader.cpp)."""
    rng = np.random.default_rng([args.seed, 2, epoch])
    wanted = args.batches_per_epoch * args.batch
    order = []
    while len(order) < wanted:
        order.extend(int(i) for i in rng.permutation(count))
    return order[:wanted]


# ------------------------------------------------------------------------------- training

def make_model():
    model = GGCNN2(3)
    for module in model.modules():
        if isinstance(module, nn.Conv2d):
            nn.init.xavier_uniform_(module.weight, gain=1.0)
            fan_in = module.weight[0].numel()
            bound = 1.0 / math.sqrt(fan_in)
            nn.init.uniform_(module.bias, -bound, bound)
    return model


def grasp_loss(outputs, targets):
    return sum(F.mse_loss(o, targets[:, i:i + 1]) for i, o in enumerate(outputs))


def validate(model, samples, args):
    """Accuracy over the validation images (train/two_phase.cpp validate, top-1, exact IoU)."""
    model.eval()
    successes = 0
    with torch.no_grad():
        for sample in samples:
            image = load_image(sample.rgb)
            m = frame(sample, image, args.crop, args.size)
            x = torch.from_numpy(normalise_rgb(warp_affine(image, m, args.size)))[None]
            q, cos, sin, width = (o[0, 0].numpy() for o in model(x))
            prediction = detected_rectangle(post_process(q, cos, sin, width), m)
            if prediction is not None and correct(prediction, sample.positives)[0]:
                successes += 1
    model.train()
    return successes / len(samples) if samples else 0.0


def duration(seconds):
    seconds = int(round(seconds))
    return f"{seconds // 3600}h{seconds // 60 % 60:02d}m" if seconds >= 3600 else \
        f"{seconds // 60}m{seconds % 60:02d}s"


def read_summary(path):
    try:
        with open(path) as f:
            summary = json.load(f)
    except OSError as e:
        raise DataError(f"{path}: cannot read summary ({e.strerror})")
    except json.JSONDecodeError as e:
        raise DataError(f"{path}: not JSON ({e})")
    names = {}
    for key in ("labelled_names", "validation_names"):
        value = summary.get(key) if isinstance(summary, dict) else None
        if not isinstance(value, list) or not all(isinstance(n, str) for n in value):
            raise DataError(f"{path}: no list of names '{key}' (the JSON object "
                            "train_rggcnn2 --json prints)")
        names[key] = value
    if not names["labelled_names"]:
        raise DataError(f"{path}: 'labelled_names' is empty")
    return names["labelled_names"], names["validation_names"]


def train(args):
    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    labelled_names, validation_names = read_summary(args.summary)
    overlap = set(labelled_names) & set(validation_names)
    if overlap:
        print(f"warning: {len(overlap)} images are both labelled and validation", file=sys.stderr)
    labelled = load_samples(args.data, labelled_names, args.summary, "labelled")
    validation = load_samples(args.data, validation_names, args.summary, "validation")
    print(f"pytorch_training: ggcnn2 on {len(labelled)} labelled images, {len(validation)} "
          f"validation, torch {torch.__version__}, {torch.get_num_threads()} threads",
          file=sys.stderr)
    model = make_model()
    model.train()
    optimiser = torch.optim.Adam(model.parameters(), lr=args.lr, betas=(0.9, 0.999), eps=1e-8,
                                 weight_decay=0.0)
    epochs, cumulative, reached = [], 0.0, None
    with ThreadPoolExecutor(max_workers=args.workers) as pool:
        for epoch in range(1, args.epochs + 1):
            start = time.perf_counter()
            order = epoch_order(len(labelled), args, epoch)
            batches = [order[i:i + args.batch] for i in range(0, len(order), args.batch)]
            pending = deque()
            submitted = 0

            def submit():
                nonlocal submitted
                if submitted < len(batches):
                    pending.append(pool.submit(make_batch, labelled, batches[submitted], args,
                                               epoch, submitted * args.batch))
                    submitted += 1

            for _ in range(PREFETCH):
                submit()
            total, images, step_seconds = 0.0, 0, 0.0
            while pending:
                x, targets = pending.popleft().result()
                submit()
                step_start = time.perf_counter()
                optimiser.zero_grad()
                loss = grasp_loss(model(x), targets)
                loss.backward()
                optimiser.step()
                step_seconds += time.perf_counter() - step_start
                value = float(loss.item())
                if not math.isfinite(value):
                    raise RuntimeError(f"epoch {epoch}: the loss is {value}")
                total += value
                images += x.shape[0]
            train_seconds = time.perf_counter() - start
            accuracy = validate(model, validation, args)
            seconds = time.perf_counter() - start
            cumulative += seconds
            mean_loss = total / max(len(batches), 1)
            epochs.append({"epoch": epoch, "mean_loss": mean_loss, "val_accuracy": accuracy,
                           "seconds": seconds, "cumulative_seconds": cumulative,
                           "train_seconds": train_seconds, "step_seconds": step_seconds,
                           "validation_seconds": seconds - train_seconds, "images": images})
            eta = cumulative / epoch * (args.epochs - epoch)
            print(f"epoch {epoch}/{args.epochs} loss {mean_loss:.4f} val_accuracy "
                  f"{accuracy:.3f} epoch {seconds:.1f} s total {cumulative:.1f} s "
                  f"{images / train_seconds:.1f} img/s ETA {duration(eta)}", file=sys.stderr)
            if reached is None and accuracy >= args.target:
                reached = epoch
                if args.stop_at_target:
                    break
    print(json.dumps({
        "framework": "pytorch", "torch_version": torch.__version__,
        "threads": torch.get_num_threads(), "epochs": epochs,
        "seconds_to_target": epochs[reached - 1]["cumulative_seconds"] if reached else None,
        "epoch_reached": reached, "target": args.target,
        "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "labelled_images": len(labelled), "validation_images": len(validation),
        "protocol": {"batch": args.batch, "batches_per_epoch": args.batches_per_epoch,
                     "lr": args.lr, "crop": args.crop, "size": args.size,
                     "augment": args.augment, "zoom_min": args.zoom_min,
                     "workers": args.workers, "seed": args.seed}}))


# ------------------------------------------------------------------------------ self-test

def self_test():
    checks = 0

    def check(condition, what):
        nonlocal checks
        if not condition:  # not assert: python -O must not skip the checks
            raise AssertionError(f"self-test failed: {what}")
        checks += 1

    def square(cx, cy, opening, jaw, degrees):
        return grasp_rectangle(cx, cy, math.radians(degrees), opening, jaw)

    close = math.isclose
    # Angles fold into [-pi/2, pi/2).
    check(close(fold_angle(PI / 2), -PI / 2), "fold(pi/2)")
    check(close(fold_angle(-PI / 2), -PI / 2), "fold(-pi/2)")
    check(abs(fold_angle(PI)) < 1e-12, "fold(pi)")
    check(close(angle_difference(math.radians(89), math.radians(-89)), math.radians(2)),
          "89 and -89 degrees are 2 apart")
    # A rectangle against itself; its 180-degree turn (same corners, other order) also matches.
    r = square(100, 80, 40, 20, 25)
    check(close(iou(r, r), 1.0), "IoU of a rectangle with itself")
    check(correct(r, [r])[0], "a rectangle matches itself")
    turned = [r[2], r[3], r[0], r[1]]
    check(close(iou(r, turned), 1.0) and correct(turned, [r])[0], "180-degree turn matches")
    # A square turned by 90 degrees about its centre: IoU 1, but 90 degrees apart: rejected.
    s = square(50, 50, 30, 30, 10)
    s90 = square(50, 50, 30, 30, 100)
    check(close(iou(s, s90), 1.0), "square turned 90 degrees: IoU 1")
    check(not correct(s90, [s])[0] and correct(s90, [s90])[0], "square turned 90: angle rule")
    # A non-square turned by 90 degrees: IoU 1/3 (20x60 over 60x20, overlap 20x20), rejected.
    n = square(50, 50, 60, 20, 0)
    n90 = square(50, 50, 60, 20, 90)
    check(close(iou(n, n90), 400 / (1200 + 1200 - 400)), "60x20 and its 90-degree turn")
    check(not correct(n90, [n])[0], "60x20 turned 90 degrees is wrong")
    # Hand examples: shifted unit squares, disjoint, contained.
    a = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]
    b = [(1.0, 0.0), (3.0, 0.0), (3.0, 2.0), (1.0, 2.0)]
    c = [(1.0, 1.0), (3.0, 1.0), (3.0, 3.0), (1.0, 3.0)]
    d = [(5.0, 5.0), (6.0, 5.0), (6.0, 6.0), (5.0, 6.0)]
    inner = [(0.5, 0.5), (1.5, 0.5), (1.5, 1.5), (0.5, 1.5)]
    check(close(iou(a, b), 2 / 6), "shifted by half: 1/3")
    check(close(iou(a, c), 1 / 7), "shifted diagonally: 1/7")
    check(iou(a, d) == 0.0, "disjoint: 0")
    check(close(iou(a, inner), 1 / 4) and close(iou(inner, a[::-1]), 1 / 4), "contained: 1/4")
    # IoU threshold is strict (> 0.25), angle threshold inclusive (<= 30 degrees).
    check(not correct(inner, [a])[0], "IoU exactly 0.25 is not enough")
    t29 = square(100, 80, 40, 20, 25 + 29)
    t31 = square(100, 80, 40, 20, 25 + 31)
    check(iou(r, t29) > 0.25 and correct(t29, [r])[0], "29 degrees apart, overlapping: correct")
    check(iou(r, t31) > 0.25 and not correct(t31, [r])[0], "31 degrees apart: rejected")
    check(correct(r, [d, t29])[0], "any truth within the angle suffices")
    # The rectangle's own angle and opening (first edge), and the middle third.
    g = [(10.0, 10.0), (40.0, 10.0), (40.0, 20.0), (10.0, 20.0)]
    check(rect_angle(g) == 0.0 and rect_opening(g) == 30.0 and rect_jaw(g) == 10.0, "edges")
    check(close(rect_angle(square(0, 0, 10, 5, 30)), math.radians(30)), "angle counter-clockwise")
    targets = draw_targets([g], 64)
    inside = pixels_inside(middle_third(g), 64, 64)
    check(len(inside[0]) == 11 * 11 and inside[1].min() == 20 and inside[1].max() == 30,
          "middle third covers x 20..30, y 10..20")
    check(targets[0].sum() == 121 and close(float(targets[3].max()), 0.2, rel_tol=1e-6) and
          targets[1].min() == 1.0 and targets[2].max() == 0.0, "target maps of a level grasp")
    # The warp: identity, a quarter turn, and a half-pixel shift round like OpenCV.
    img = np.random.default_rng(1).integers(0, 256, (5, 5, 3)).astype(np.uint8)
    check(np.array_equal(warp_affine(img, (1.0, 0.0, 0.0, 0.0, 1.0, 0.0), 5), img), "identity")
    check(np.array_equal(warp_affine(img, rotation_about(PI / 2, 2.0, 2.0), 5),
                         np.rot90(img, 1)), "quarter turn counter-clockwise")
    row = np.array([[[10], [20], [31]]] * 3, np.uint8)
    shifted = warp_affine(row, (1.0, 0.0, 0.5, 0.0, 1.0, 0.0), 3)[0, :, 0]
    check(list(shifted) == [15, 15, 26], "half-pixel shift with reflect-101 border")
    # Crop of a 640x480 image about its centre: the window starts at (170, 90).
    m = crop_transform(319.5, 239.5, 640, 480, 300, 300)
    check(m == (1.0, 0.0, -170.0, 0.0, 1.0, -90.0), "plain crop")
    m = crop_transform(319.5, 239.5, 640, 480, 300, 150)
    check(close(apply_affine(m, 170.5, 90.5)[0], 0.0, abs_tol=1e-12), "resize pixel centres")
    # Detection: a peak maps back through the crop; the Gaussian keeps a constant map.
    maps = np.zeros((100, 100), np.float32)
    maps[40:43, 60:63] = 1.0
    q = gaussian_filter(maps, 2.0)
    check(best_peak(q) == (41, 61), "peak at the blob centre")
    check(best_peak(np.full((100, 100), 0.1, np.float32)) is None, "no peak below 0.2")
    check(np.allclose(gaussian_filter(np.full((9, 9), 3.0, np.float32), 2.0), 3.0), "constant")
    angle = np.zeros((100, 100), np.float32)
    width = np.full((100, 100), 30.0, np.float32)
    rect = detected_rectangle((q, angle, width),
                              (1.0, 0.0, -170.0, 0.0, 1.0, -90.0))
    cx, cy = centre(rect)
    check(close(cx, 231.0) and close(cy, 131.0) and close(rect_opening(rect), 30.0) and
          close(rect_jaw(rect), 15.0), "detected grasp in source pixels")
    print(f"self-test: {checks} checks passed", file=sys.stderr)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", help="Cornell folder (pcdNNNNr.png, pcdNNNNcpos.txt)")
    parser.add_argument("--summary", help="train_rggcnn2 --json output (labelled_names, "
                        "validation_names)")
    parser.add_argument("--epochs", type=int, default=40)
    parser.add_argument("--batches-per-epoch", type=int, default=30)
    parser.add_argument("--batch", type=int, default=8)
    parser.add_argument("--lr", type=float, default=1e-3)
    parser.add_argument("--crop", type=int, default=300)
    parser.add_argument("--size", type=int, default=0, help="network input (default: --crop)")
    parser.add_argument("--zoom-min", type=float, default=0.5)
    parser.add_argument("--no-augment", dest="augment", action="store_false",
                        help="no random rotation and zoom (the protocol uses them)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--workers", type=int, default=2, help="threads preparing batches")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--target", type=float, default=0.55)
    parser.add_argument("--stop-at-target", action="store_true")
    parser.add_argument("--self-test", action="store_true", help="check the geometry and exit")
    args = parser.parse_args()
    if args.self_test:
        self_test()
        return 0
    if not args.data or not args.summary:
        parser.error("--data and --summary are required (or --self-test)")
    args.size = args.size or args.crop
    if args.size % 4 or args.size <= 0 or args.crop <= 0:
        parser.error("--size must be a positive multiple of 4 (GGCNN2 pools twice)")
    if not 0 < args.zoom_min <= 1:
        parser.error("--zoom-min must be in (0, 1]")
    if min(args.epochs, args.batches_per_epoch, args.batch, args.threads, args.workers) < 1:
        parser.error("--epochs, --batches-per-epoch, --batch, --threads and --workers must be "
                     ">= 1")
    try:
        train(args)
    except DataError as e:
        print(f"pytorch_training: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
