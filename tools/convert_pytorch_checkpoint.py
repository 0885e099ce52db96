#!/usr/bin/python3
"""convert_pytorch_checkpoint: a PyTorch state_dict (.pt) of dougsm/ggcnn's GGCNN or GGCNN2 ->
a vqgrasp checkpoint (safetensors, format version 1), so weights published for those models run
in vqgrasp. Needs Debian's python3-torch (run it with /usr/bin/python3); vqgrasp itself never
runs Python.

vqgrasp's GGCNN keeps dougsm's names (conv1 ... convt3, pos_output ...); its GGCNN2 with
upsampling "transposed" keeps dougsm's Sequential indices (features.0 ... features.16), so the
mapping below is the identity on names, checked key by key and shape by shape. A DataParallel
"module." prefix is removed. The model options (input channels, filter sizes) are read off the
weight shapes; GGCNN2's dilations are not in the weights and come from --dilations.

usage: convert_pytorch_checkpoint.py --model {ggcnn,ggcnn2} IN.pt OUT.safetensors
exit status: 0 done, 1 a file cannot be read or does not fit the model, 2 bad usage.
"""
import argparse
import json
import os
import struct
import sys
import tempfile

HEADS = ["pos_output", "cos_output", "sin_output", "width_output"]
GGCNN_LAYERS = ["conv1", "conv2", "conv3", "convt1", "convt2", "convt3"]
GGCNN2_LAYERS = ["features.%d" % i for i in (0, 2, 5, 7, 10, 12, 14, 16)]


class ConversionError(Exception):
    pass


def dougsm_to_vqgrasp(model):
    """dougsm parameter name -> vqgrasp parameter name, for every parameter of `model`."""
    layers = GGCNN_LAYERS if model == "ggcnn" else GGCNN2_LAYERS
    names = [layer + suffix for layer in layers + HEADS for suffix in (".weight", ".bias")]
    return {name: name for name in names}


def options_from_shapes(model, shapes, dilations):
    """vqgrasp model options that reproduce the weight shapes of a dougsm state_dict."""
    if model == "ggcnn":
        return {"input_channels": shapes["conv1.weight"][1],
                "filters": [shapes["conv1.weight"][0], shapes["conv2.weight"][0],
                            shapes["conv3.weight"][0], shapes["convt1.weight"][1],
                            shapes["convt2.weight"][1], shapes["convt3.weight"][1]]}
    return {"input_channels": shapes["features.0.weight"][1],
            "filters": [shapes["features.0.weight"][0], shapes["features.5.weight"][0],
                        shapes["features.10.weight"][0], shapes["features.14.weight"][1]],
            "dilations": dilations, "upsampling": "transposed"}


def read_state_dict(path):
    import torch
    if not os.path.isfile(path):
        raise ConversionError("%s: no such file" % path)
    try:
        loaded = torch.load(path, map_location="cpu")
    except Exception as e:  # a pickle of a whole model needs its class; say what to do instead
        raise ConversionError("%s: cannot be loaded as a state_dict (%s); save "
                              "model.state_dict() instead of the whole model" % (path, e))
    if isinstance(loaded, torch.nn.Module):
        loaded = loaded.state_dict()
    for key in ("state_dict", "model_state_dict"):
        if isinstance(loaded, dict) and isinstance(loaded.get(key), dict):
            loaded = loaded[key]
    if not isinstance(loaded, dict) or not all(torch.is_tensor(v) for v in loaded.values()):
        raise ConversionError("%s: holds no state_dict of tensors" % path)
    return {(k[len("module."):] if k.startswith("module.") else k): v for k, v in loaded.items()}


def convert(state, model, dilations, source):
    mapping = dougsm_to_vqgrasp(model)
    missing = sorted(set(mapping) - set(state))
    unexpected = sorted(set(state) - set(mapping))
    if missing or unexpected:
        raise ConversionError("%s: is not a dougsm/ggcnn %s state_dict (missing: %s; unexpected: "
                              "%s)" % (source, model.upper(), ", ".join(missing) or "none",
                                       ", ".join(unexpected) or "none"))
    shapes = {k: list(v.shape) for k, v in state.items()}
    options = options_from_shapes(model, shapes, dilations)
    tensors = [(mapping[k], state[k].detach().float().contiguous()) for k in mapping]
    metadata = {"format_version": "1", "model": model, "options": json.dumps(options),
                "phase": "converted", "source": os.path.basename(source),
                "converter": "convert_pytorch_checkpoint.py"}
    return tensors, metadata


def write_safetensors(path, tensors, metadata):
    """safetensors with json + struct, written to a temporary file that is renamed into place."""
    header = {"__metadata__": metadata}
    offset = 0
    for name, t in tensors:
        size = t.numel() * 4
        header[name] = {"dtype": "F32", "shape": list(t.shape),
                        "data_offsets": [offset, offset + size]}
        offset += size
    text = json.dumps(header).encode()
    text += b" " * ((8 - len(text) % 8) % 8)
    folder = os.path.dirname(os.path.abspath(path))
    handle, temporary = tempfile.mkstemp(dir=folder, prefix=".convert-", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as out:
            out.write(struct.pack("<Q", len(text)))
            out.write(text)
            for _, t in tensors:
                out.write(t.numpy().astype("<f4").tobytes())
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def main(argv):
    parser = argparse.ArgumentParser(prog="convert_pytorch_checkpoint",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--model", required=True, choices=["ggcnn", "ggcnn2"])
    parser.add_argument("--dilations", default="2,4",
                        help="GGCNN2's two dilations (not stored in the weights)")
    parser.add_argument("input", help="PyTorch state_dict (.pt)")
    parser.add_argument("output", help="vqgrasp checkpoint (.safetensors)")
    args = parser.parse_args(argv)
    try:
        dilations = [int(v) for v in args.dilations.split(",")]
        if len(dilations) != 2:
            raise ValueError
    except ValueError:
        parser.error("--dilations needs two integers, like 2,4")
    try:
        import torch  # noqa: F401
    except ImportError:
        print("convert_pytorch_checkpoint: error: this Python has no torch (use /usr/bin/python3 "
              "with Debian's python3-torch)", file=sys.stderr)
        return 1
    try:
        tensors, metadata = convert(read_state_dict(args.input), args.model, dilations,
                                    args.input)
        write_safetensors(args.output, tensors, metadata)
    except (ConversionError, OSError) as e:
        print("convert_pytorch_checkpoint: error: %s" % e, file=sys.stderr)
        return 1
    print("wrote %s (%s, %d tensors)" % (args.output, args.model, len(tensors)), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
