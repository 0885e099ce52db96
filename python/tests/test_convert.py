"""import_checkpoint and export_onnx give what the tools of those names write from the same
files; and the package documents itself: docstrings on everything, a .pyi stub that names the
whole public API, help(vqgrasp) that reads as a guide."""

import ast
import pathlib
import pydoc

import numpy as np
import pytest

import fixtures
import vqgrasp


def test_import_checkpoint_equals_the_tool(released, cornell, tmp_path):
    model = vqgrasp.import_checkpoint(fixtures.RELEASED_GGCNN2, tmp_path / "mine.safetensors")
    assert (model.name, model.input, model.crop_size) == ("ggcnn2", "depth", 300)
    assert model.metadata["source"] == fixtures.RELEASED_GGCNN2.name
    theirs = vqgrasp.load(released)
    rgb = vqgrasp.read_image(cornell / "pcd0150r.png")
    depth = vqgrasp.read_depth(cornell / "pcd0150d.tiff")
    for name, array in model.predict(rgb, depth).items():
        np.testing.assert_array_equal(array, theirs.predict(rgb, depth)[name])
    with pytest.raises(ValueError, match="ggcnn"):
        vqgrasp.import_checkpoint(fixtures.RELEASED_GGCNN2, tmp_path / "other.safetensors",
                                  model="grconvnet3")
    assert not (tmp_path / "other.safetensors").exists()


def test_export_onnx_equals_the_tool(made, tmp_path, tool):
    checkpoint = made / "rgbd_run" / "best.safetensors"
    tool("export_onnx", checkpoint, tmp_path / "theirs.onnx")
    exported = vqgrasp.export_onnx(checkpoint, tmp_path / "mine.onnx")
    assert exported == {"model": "ggcnn2", "input_shape": (1, 4, 32, 32)}
    assert (tmp_path / "mine.onnx").read_bytes() == (tmp_path / "theirs.onnx").read_bytes()
    assert vqgrasp.export_onnx(checkpoint, tmp_path / "64.onnx", size=64)["input_shape"] == (1, 4, 64, 64)


def public_objects():
    for name in vqgrasp.__all__:
        obj = getattr(vqgrasp, name)
        yield name, obj
        if isinstance(obj, type):
            for member, value in vars(obj).items():
                if not member.startswith("_"):
                    yield f"{name}.{member}", value


def test_every_public_object_has_a_docstring():
    missing = [name for name, obj in public_objects() if not (getattr(obj, "__doc__", "") or "").strip()]
    assert missing == []


def test_the_stub_names_the_whole_api_and_ships_with_the_package():
    package = pathlib.Path(vqgrasp.__file__).parent
    assert (package / "py.typed").exists()
    stub = ast.parse((package / "__init__.pyi").read_text())
    named = {node.name for node in stub.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    assert named == set(vqgrasp.__all__)
    for node in stub.body:
        if isinstance(node, ast.ClassDef):
            members = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
            actual = {m for m in vars(getattr(vqgrasp, node.name)) if not m.startswith("_")}
            assert actual - {"__init__"} <= members | {"__init__"}, node.name


def test_help_reads_as_a_guide():
    text = pydoc.render_doc(vqgrasp, renderer=pydoc.plaintext)
    for words in ("model = vqgrasp.load(", "OSError", "releases the GIL", "class CornellDataset",
                  "detect(self: vqgrasp._vqgrasp.Model, rgb", "Loads a grasp model checkpoint", "plan_grasp("):
        assert words in text, words
