"""load / predict / detect: the grasps equal predict_grasp's on the same image and window (to
1e-6, counts exactly), the maps come out without a copy, and the grasps read the same as
objects, dicts and a structured array."""

import numpy as np
import pytest

import vqgrasp


def assert_same_grasps(python, tool_grasps):
    assert len(python) == len(tool_grasps)
    for mine, theirs in zip(python.as_dicts(), tool_grasps):
        assert mine.keys() == theirs.keys()
        for key in ("center", "corners", "angle", "angle_deg", "opening", "jaw", "quality"):
            np.testing.assert_allclose(mine[key], theirs[key], rtol=0, atol=1e-6, err_msg=key)


@pytest.mark.parametrize("window", [(), ("--roi", "200,150,240,220"), ("--center", "300,260")])
def test_detect_equals_predict_grasp_on_a_real_image(released, cornell, tool_json, window):
    image, depth = cornell / "pcd0140r.png", cornell / "pcd0140d.tiff"
    theirs = tool_json("predict_grasp", image, "--checkpoint", released, "--depth", depth,
                       "--grasps", 3, *window)
    model = vqgrasp.load(released)
    keywords = {}
    if window:
        numbers = [float(v) for v in window[1].split(",")]
        keywords = {"roi": numbers} if window[0] == "--roi" else {"center": numbers}
    found = model.detect(vqgrasp.read_image(image), vqgrasp.read_depth(depth), top_k=3, **keywords)
    assert len(found) >= 1, "the released network finds grasps here"
    assert_same_grasps(found, theirs["grasps"])


def test_detect_equals_predict_grasp_for_a_trained_rgb_run(made, tool_json):
    data = made / "data" / "01"
    for image in sorted(data.glob("pcd*r.png"))[:3]:
        theirs = tool_json("predict_grasp", image, "--checkpoint", made / "rgb_run", "--grasps", 5)
        found = vqgrasp.load(made / "rgb_run" / "best.safetensors").detect(
            vqgrasp.read_image(image), top_k=5)
        assert_same_grasps(found, theirs["grasps"])


def test_the_model_reports_its_preprocessing(released, made):
    model = vqgrasp.load(released)
    assert (model.name, model.input, model.crop_size, model.input_size) == ("ggcnn2", "depth", 300, 300)
    assert model.metadata["phase"] == "imported"
    run = vqgrasp.load(made / "rgb_run" / "best.safetensors")
    assert (run.input, run.crop_size, run.input_size) == ("rgb", 240, 32)
    assert run.held_out and all(name.startswith("pcd") for name in run.held_out)
    assert "ggcnn2" in repr(run)


def test_maps_are_the_detections_maps_without_a_copy(released, cornell):
    model = vqgrasp.load(released)
    rgb = vqgrasp.read_image(cornell / "pcd0150r.png")
    depth = vqgrasp.read_depth(cornell / "pcd0150d.tiff")
    maps = model.predict(rgb, depth)
    found = model.detect(rgb, depth)
    assert sorted(maps) == ["angle", "quality", "width"]
    for name, array in maps.items():
        assert array.shape == (300, 300) and array.dtype == np.float32
        assert not array.flags.owndata, f"{name} was copied"
        np.testing.assert_array_equal(array, getattr(found, name))
    best = found.best
    x, y = found.image_to_maps @ np.array([*best.center, 1.0])
    assert maps["quality"][int(round(y)), int(round(x))] == pytest.approx(best.quality, abs=1e-6)
    assert -np.pi / 2 <= best.angle < np.pi / 2


def test_grasps_as_objects_dicts_and_a_structured_array(released, cornell):
    model = vqgrasp.load(released)
    rgb = vqgrasp.read_image(cornell / "pcd0140r.png")
    depth = vqgrasp.read_depth(cornell / "pcd0140d.tiff")
    found = model.detect(rgb, depth, top_k=0)
    assert len(found) == 3, "top_k=0 gives every peak (three here)"
    assert model.detect(rgb, depth, top_k=2).as_dicts() == found.as_dicts()[:2]
    table = found.to_array()
    assert table.dtype.names == ("center_x", "center_y", "angle", "opening", "jaw", "quality", "corners")
    assert table.shape == (len(found),) and table["corners"].shape == (len(found), 4, 2)
    for row, grasp, as_dict in zip(table, found, found.as_dicts()):
        assert (row["center_x"], row["center_y"]) == grasp.center
        assert row["quality"] == grasp.quality == as_dict["quality"]
        assert grasp.length == grasp.opening and grasp.width == grasp.jaw
        np.testing.assert_array_equal(row["corners"], grasp.corners)
        assert grasp.as_dict() == as_dict
    assert list(np.argsort(-table["quality"], kind="stable")) == list(range(len(found)))
    assert found[-1].quality == found.grasps[-1].quality
    with pytest.raises(IndexError):
        found[len(found)]


def test_no_grasp_above_the_threshold_is_an_empty_detection(released, cornell, tool_json):
    image, depth = cornell / "pcd0101r.png", cornell / "pcd0101d.tiff"
    assert tool_json("predict_grasp", image, "--checkpoint", released, "--depth", depth)["grasps"] == []
    empty = vqgrasp.load(released).detect(vqgrasp.read_image(image), vqgrasp.read_depth(depth))
    assert len(empty) == 0 and empty.best is None and empty.to_array().shape == (0,)
