"""Datasets as numpy and evaluate: the per-image results equal evaluate_iou's on the same model,
images and options (to 1e-6, counts exactly), on real Cornell images and on a trained run's
held-out ones."""

import math

import numpy as np
import pytest

import vqgrasp


def assert_same_evaluation(mine, theirs):
    assert mine.keys() == theirs.keys()
    for key in ("images", "successes", "missing", "undetected", "top_n", "iou"):
        assert mine[key] == theirs[key], key
    np.testing.assert_allclose(mine["accuracy"], theirs["accuracy"], atol=1e-6)
    np.testing.assert_allclose(mine["ci95"], theirs["ci95"], atol=1e-6)
    assert len(mine["per_image"]) == len(theirs["per_image"])
    for a, b in zip(mine["per_image"], theirs["per_image"]):
        assert a.keys() == b.keys()
        for key, value in a.items():
            if isinstance(value, float) or isinstance(b[key], float):
                assert (value is None) == (b[key] is None), key
                if value is not None and not math.isnan(value):
                    assert value == pytest.approx(b[key], abs=1e-6), (a["id"], key)
            else:
                assert value == b[key], (a["id"], key)


@pytest.mark.parametrize("options", [(), ("--top-n", "2"), ("--protocol", "authors")])
def test_evaluate_equals_evaluate_iou_on_real_images(released, cornell, tool_json, options):
    theirs = tool_json("evaluate_iou", "--data", cornell, "--checkpoint", released,
                       "--split", "all", *options)
    keywords = {"top_n": 2} if "--top-n" in options else {}
    if "--protocol" in options:
        keywords = {"protocol": "authors"}
    mine = vqgrasp.evaluate(vqgrasp.load(released), vqgrasp.CornellDataset(cornell), "all",
                            **keywords)
    assert mine.images == 20 and mine.successes == theirs["successes"] > 0
    assert_same_evaluation(mine.as_dict(), theirs)


def test_evaluate_scores_a_runs_held_out_images_as_evaluate_iou_does(made, tool_json):
    theirs = tool_json("evaluate_iou", "--data", made / "data", "--checkpoint", made / "rgb_run")
    model = vqgrasp.load(made / "rgb_run" / "best.safetensors")
    mine = vqgrasp.evaluate(model, vqgrasp.CornellDataset(made / "data"), "held_out")
    assert [r["id"] for r in mine.per_image] == [r["id"] for r in theirs["per_image"]]
    assert_same_evaluation(mine.as_dict(), theirs)
    assert "accuracy" in str(mine) and mine.to_csv().startswith("id,folder,success")


def test_a_cornell_dataset_as_numpy(cornell):
    dataset = vqgrasp.CornellDataset(cornell)
    assert (len(dataset), dataset.kind) == (20, "cornell")
    names = [s.name for s in dataset]
    assert names[0] == "pcd0100" and len(set(names)) == 20
    sample = dataset[0]
    rgb, depth = sample.rgb(), sample.depth()
    assert rgb.shape == (480, 640, 3) and rgb.dtype == np.uint8
    np.testing.assert_array_equal(rgb, vqgrasp.read_image(sample.files["rgb"]))
    assert depth.shape == (480, 640) and depth.dtype == np.float32
    assert sample.positives.ndim == 3 and sample.positives.shape[1:] == (4, 2)
    with_nan = next(s for s in dataset if s.name == "pcd0132")
    assert with_nan.dropped_nan_positive > 0
    assert not np.isnan(with_nan.positives).any()
    train, test = dataset.split("image")
    assert len(train) == 18 and len(test) == 2 and dataset.select("image") == test
    assert dataset[-1].name == names[-1]
    with pytest.raises(IndexError):
        dataset[20]


def test_a_jacquard_dataset_and_the_built_in_one(made):
    import fixtures
    jacquard = fixtures.SHARED_DIR / "jacquard_samples"
    if not jacquard.exists():
        pytest.skip(f"no Jacquard samples at {jacquard}")
    dataset = vqgrasp.JacquardDataset(jacquard)
    assert (len(dataset), dataset.kind) == (33, "jacquard")
    assert dataset[0].rgb().shape == (1024, 1024, 3)
    synthetic = vqgrasp.CornellDataset(made / "data")
    assert len(synthetic) == 6 and synthetic.kind == "cornell"
