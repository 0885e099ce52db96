"""Bad input as Python exceptions with the library's messages (the tools print the same message
after "TOOL: error: "): files as OSError, bad arguments as ValueError; and a refused call writes
nothing."""

import pathlib
import shutil

import numpy as np
import pytest

import vqgrasp
from conftest import snapshot


def tool_error(tool, name, *args):
    """The message of the tool's one error line."""
    done = tool(name, *args, check=False)
    assert done.returncode in (1, 2), done.stderr
    line = done.stderr.strip().splitlines()[-1]
    assert line.startswith(f"{name}: error: "), line
    return line[len(f"{name}: error: "):]


@pytest.fixture
def work(tmp_path, made):
    """A folder with a corrupt and a truncated checkpoint and a file that is no image."""
    checkpoint = (made / "rgb_run" / "last.safetensors").read_bytes()
    corrupt = bytearray(checkpoint)
    corrupt[10] = corrupt[11] = 0xFF  # inside the header's JSON
    (tmp_path / "corrupt.safetensors").write_bytes(bytes(corrupt))
    (tmp_path / "truncated.safetensors").write_bytes(checkpoint[:300])
    (tmp_path / "not_an_image.png").write_text("not an image\n")
    shutil.copy(made / "data" / "01" / "pcd0100r.png", tmp_path / "image.png")
    return tmp_path


@pytest.mark.parametrize("name", ["missing.safetensors", "corrupt.safetensors",
                                  "truncated.safetensors"])
def test_a_checkpoint_that_cannot_be_read_is_an_oserror_with_the_tools_message(work, tool, name):
    before = snapshot(work)
    expected = tool_error(tool, "predict_grasp", work / "image.png", "--checkpoint", work / name)
    with pytest.raises(OSError) as error:
        vqgrasp.load(work / name)
    assert str(error.value) == expected
    assert str(work / name) in expected
    assert snapshot(work) == before


def test_an_unreadable_image_is_an_oserror_naming_it(work, tool, made):
    expected = tool_error(tool, "predict_grasp", work / "not_an_image.png", "--checkpoint",
                          made / "rgb_run")
    with pytest.raises(OSError) as error:
        vqgrasp.read_image(work / "not_an_image.png")
    assert str(error.value) == expected
    with pytest.raises(OSError, match="missing.tiff"):
        vqgrasp.read_depth(work / "missing.tiff")


def test_a_size_other_than_the_trained_one_is_a_value_error(made):
    with pytest.raises(ValueError, match="trained with crop_size 240, not 300"):
        vqgrasp.load(made / "rgb_run" / "best.safetensors", crop_size=300)


def test_refused_writes_leave_nothing(work, made):
    before = snapshot(work)
    image = np.zeros((8, 8, 3), np.uint8)
    with pytest.raises(OSError):
        vqgrasp.write_png(work / "no_such_folder" / "out.png", image)
    with pytest.raises(ValueError, match="^image: "):
        vqgrasp.write_png(work / "grey.png", np.zeros((8, 8), np.uint8))
    with pytest.raises(OSError, match="corrupt.safetensors"):
        vqgrasp.export_onnx(work / "corrupt.safetensors", work / "model.onnx")
    with pytest.raises(OSError, match="not_an_image.png"):
        vqgrasp.import_checkpoint(work / "not_an_image.png", work / "imported.safetensors")
    with pytest.raises(ValueError, match="is not a grasp model"):
        vqgrasp.train(work / "run", model="resnet", data=made / "data")
    with pytest.raises(OSError, match="missing_data"):
        vqgrasp.train(work / "run", data=work / "missing_data")
    with pytest.raises(TypeError, match="unexpected keyword argument 'epoch'"):
        vqgrasp.train(work / "run", epoch=3)
    with pytest.raises(TypeError, match="epochs='three' has the wrong type"):
        vqgrasp.train(work / "run", epochs="three")
    with pytest.raises(OSError, match="no such file"):
        vqgrasp.train(work / "run", resume=True)
    with pytest.raises(ValueError, match="kinect"):
        vqgrasp.Dataset(work, kind="kinect")
    with pytest.raises(ValueError, match="split"):
        vqgrasp.Dataset(made / "data").split("halves")
    assert snapshot(work) == before
    assert not (work / "run").exists()
