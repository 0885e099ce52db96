"""ctest tools.convert_pytorch_checkpoint: builds randomly initialised dougsm/ggcnn GGCNN and
GGCNN2 models in PyTorch (their architecture, written out here), saves their state_dicts, runs
tools/convert_pytorch_checkpoint.py on them, records PyTorch's outputs for a fixed input, then
runs the C++ test Converter.* (in test_models), which loads the converted files and compares.
Exits 77 (ctest's skip) when /usr/bin/python3 has no torch.

usage: test_converter.py CONVERTER TEST_BINARY WORK_DIR
"""
import contextlib
import importlib.util
import io
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "fixtures"))

try:
    import torch
    import torch.nn as nn
    import torch.nn.functional as F
except ImportError:
    print("skipping: %s has no torch (install Debian's python3-torch)" % sys.executable)
    sys.exit(77)

from safetensors_writer import save  # noqa: E402


class DougsmGGCNN(nn.Module):
    def __init__(self, c=1):
        super().__init__()
        f, k, s = [32, 16, 8, 8, 16, 32], [9, 5, 3, 3, 5, 9], [3, 2, 2, 2, 2, 3]
        self.conv1 = nn.Conv2d(c, f[0], k[0], stride=s[0], padding=3)
        self.conv2 = nn.Conv2d(f[0], f[1], k[1], stride=s[1], padding=2)
        self.conv3 = nn.Conv2d(f[1], f[2], k[2], stride=s[2], padding=1)
        self.convt1 = nn.ConvTranspose2d(f[2], f[3], k[3], stride=s[3], padding=1, output_padding=1)
        self.convt2 = nn.ConvTranspose2d(f[3], f[4], k[4], stride=s[4], padding=2, output_padding=1)
        self.convt3 = nn.ConvTranspose2d(f[4], f[5], k[5], stride=s[5], padding=3, output_padding=1)
        self.pos_output = nn.Conv2d(f[5], 1, 2)
        self.cos_output = nn.Conv2d(f[5], 1, 2)
        self.sin_output = nn.Conv2d(f[5], 1, 2)
        self.width_output = nn.Conv2d(f[5], 1, 2)

    def forward(self, x):
        for layer in (self.conv1, self.conv2, self.conv3, self.convt1, self.convt2, self.convt3):
            x = F.relu(layer(x))
        return self.pos_output(x), self.cos_output(x), self.sin_output(x), self.width_output(x)


class DougsmGGCNN2(nn.Module):
    def __init__(self, c=1, f=(16, 16, 32, 16), d=(2, 4)):
        super().__init__()
        self.features = nn.Sequential(
            nn.Conv2d(c, f[0], 11, padding=5), nn.ReLU(inplace=True),
            nn.Conv2d(f[0], f[0], 5, padding=2), nn.ReLU(inplace=True),
            nn.MaxPool2d(2, stride=2),
            nn.Conv2d(f[0], f[1], 5, padding=2), nn.ReLU(inplace=True),
            nn.Conv2d(f[1], f[1], 5, padding=2), nn.ReLU(inplace=True),
            nn.MaxPool2d(2, stride=2),
            nn.Conv2d(f[1], f[2], 5, dilation=d[0], padding=2 * d[0]), nn.ReLU(inplace=True),
            nn.Conv2d(f[2], f[2], 5, dilation=d[1], padding=2 * d[1]), nn.ReLU(inplace=True),
            nn.ConvTranspose2d(f[2], f[3], 3, stride=2, padding=1, output_padding=1),
            nn.ReLU(inplace=True),
            nn.ConvTranspose2d(f[3], f[3], 3, stride=2, padding=1, output_padding=1),
            nn.ReLU(inplace=True))
        self.pos_output = nn.Conv2d(f[3], 1, 1)
        self.cos_output = nn.Conv2d(f[3], 1, 1)
        self.sin_output = nn.Conv2d(f[3], 1, 1)
        self.width_output = nn.Conv2d(f[3], 1, 1)

    def forward(self, x):
        x = self.features(x)
        return self.pos_output(x), self.cos_output(x), self.sin_output(x), self.width_output(x)


def load_converter(path):
    """The converter as a module, so its main() runs in this process (one torch import)."""
    spec = importlib.util.spec_from_file_location("convert_pytorch_checkpoint", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main(converter_path, test_binary, work):
    converter = load_converter(converter_path)
    os.makedirs(work, exist_ok=True)
    torch.manual_seed(3)
    for name, model in (("ggcnn", DougsmGGCNN()), ("ggcnn2", DougsmGGCNN2())):
        pt = os.path.join(work, name + ".pt")
        torch.save({"module." + k: v for k, v in model.state_dict().items()}, pt)
        if converter.main(["--model", name, pt, os.path.join(work, name + ".safetensors")]) != 0:
            return 1
        x = torch.rand(2, 1, 96, 96)
        with torch.no_grad():
            outs = model(x)
        case = {"input": x}
        case.update({"out." + k: v for k, v in zip(["pos", "cos", "sin", "width"], outs)})
        save(os.path.join(work, name + "_case.safetensors"), case)
    errors = io.StringIO()
    with contextlib.redirect_stderr(errors):
        status = converter.main(["--model", "ggcnn2", os.path.join(work, "ggcnn.pt"),
                                 os.path.join(work, "wrong.safetensors")])
    if status != 1 or "missing: features.0.bias" not in errors.getvalue():
        print("converter accepted a GGCNN state_dict as GGCNN2: %r" % errors.getvalue())
        return 1
    env = dict(os.environ, VQG_CONVERTER_DIR=work)
    return subprocess.run([test_binary, "--gtest_filter=Converter.*"], env=env).returncode


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
