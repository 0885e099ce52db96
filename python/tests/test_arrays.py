"""Every image layout the module takes gives the grasps of the plain C-ordered array: uint8 RGB
in C or Fortran order, strided and padded views, B, G, R (bgr=True, viewed without a copy);
float32 depth (H, W) or (H, W, 1) in any order. Any other shape or dtype is a ValueError that
names the argument, its shape and its dtype."""

import numpy as np
import pytest

import vqgrasp


@pytest.fixture(scope="module")
def scene(released, cornell):
    rgb = vqgrasp.read_image(cornell / "pcd0140r.png")
    depth = vqgrasp.read_depth(cornell / "pcd0140d.tiff")
    model = vqgrasp.load(released)
    return model, rgb, depth, model.detect(rgb, depth, top_k=5).as_dicts()


def padded(array):
    """The same pixels inside a bigger buffer: rows with padding after them."""
    big = np.zeros((array.shape[0], array.shape[1] + 7) + array.shape[2:], array.dtype)
    big[:, : array.shape[1]] = array
    return big[:, : array.shape[1]]


RGB_LAYOUTS = {
    "c_order": lambda a: np.ascontiguousarray(a),
    "fortran_order": np.asfortranarray,
    "padded_rows": padded,
    "reversed_columns_twice": lambda a: a[:, ::-1][:, ::-1],
    "channel_planes": lambda a: np.moveaxis(np.ascontiguousarray(np.moveaxis(a, 2, 0)), 0, 2),
}
DEPTH_LAYOUTS = {
    "c_order": np.ascontiguousarray,
    "fortran_order": np.asfortranarray,
    "padded_rows": padded,
    "hw1": lambda a: a[:, :, None],
    "hw1_fortran": lambda a: np.asfortranarray(a[:, :, None]),
}


@pytest.mark.parametrize("layout", sorted(RGB_LAYOUTS))
def test_every_rgb_layout_detects_the_same(scene, layout):
    model, rgb, depth, expected = scene
    view = RGB_LAYOUTS[layout](rgb)
    np.testing.assert_array_equal(view, rgb)
    assert model.detect(view, depth, top_k=5).as_dicts() == expected


@pytest.mark.parametrize("layout", sorted(DEPTH_LAYOUTS))
def test_every_depth_layout_detects_the_same(scene, layout):
    model, rgb, depth, expected = scene
    assert model.detect(rgb, DEPTH_LAYOUTS[layout](depth), top_k=5).as_dicts() == expected


def test_bgr_arrays_as_opencv_gives_them(scene):
    model, rgb, depth, expected = scene
    bgr = np.ascontiguousarray(rgb[:, :, ::-1])
    assert model.detect(bgr, depth, top_k=5, bgr=True).as_dicts() == expected
    assert model.detect(rgb[:, :, ::-1], depth, top_k=5, bgr=True).as_dicts() == expected
    assert model.detect(padded(bgr), depth, top_k=5, bgr=True).as_dicts() == expected


def test_a_strided_view_detects_as_its_copy(scene):
    model, rgb, depth, _ = scene
    view_rgb, view_depth = rgb[::2, 1::2], depth[::2, 1::2]
    assert not view_rgb.flags.c_contiguous and not view_depth.flags.c_contiguous
    assert (model.detect(view_rgb, view_depth, top_k=3).as_dicts() ==
            model.detect(view_rgb.copy(), view_depth.copy(), top_k=3).as_dicts())


BAD_RGB = {
    "grey (H, W)": (np.zeros((48, 64), np.uint8), "shape (48, 64) and dtype uint8"),
    "four channels": (np.zeros((48, 64, 4), np.uint8), "shape (48, 64, 4) and dtype uint8"),
    "float32": (np.zeros((48, 64, 3), np.float32), "shape (48, 64, 3) and dtype float32"),
    "uint16": (np.zeros((48, 64, 3), np.uint16), "dtype uint16"),
    "empty": (np.zeros((0, 64, 3), np.uint8), "the image is empty"),
}


@pytest.mark.parametrize("case", sorted(BAD_RGB))
def test_a_bad_rgb_array_is_a_value_error_naming_it(scene, case):
    model, _, depth, _ = scene
    array, expected = BAD_RGB[case]
    with pytest.raises(ValueError, match="^rgb: ") as error:
        model.detect(array, depth)
    assert expected in str(error.value)


BAD_DEPTH = {
    "float64": (np.zeros((480, 640)), "dtype float64"),
    "uint16": (np.zeros((480, 640), np.uint16), "dtype uint16"),
    "three channels": (np.zeros((480, 640, 3), np.float32), "shape (480, 640, 3)"),
    "a list": ([[0.5] * 640] * 480, "got <class 'list'>"),
}


@pytest.mark.parametrize("case", sorted(BAD_DEPTH))
def test_a_bad_depth_array_is_a_value_error_naming_it(scene, case):
    model, rgb, _, _ = scene
    array, expected = BAD_DEPTH[case]
    with pytest.raises(ValueError, match="^depth: ") as error:
        model.predict(rgb, array)
    assert expected in str(error.value)


def test_a_depth_model_without_depth_says_what_it_needs(scene):
    model, rgb, _, _ = scene
    with pytest.raises(ValueError, match="a depth model needs a depth image"):
        model.detect(rgb)


def test_bad_windows_and_counts(scene):
    model, rgb, depth, _ = scene
    with pytest.raises(ValueError, match="roi: expected"):
        model.detect(rgb, depth, roi=(1, 2, 3))
    with pytest.raises(ValueError, match="both"):
        model.detect(rgb, depth, roi=(0, 0, 100, 100), center=(50, 50))
    with pytest.raises(ValueError, match="top_k"):
        model.detect(rgb, depth, top_k=-1)
