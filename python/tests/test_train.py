"""train: train_rggcnn2's run folder from keyword options, a progress callback after every epoch
that stops the run when it returns False, and resuming (by train(out, resume=True) or by
train_rggcnn2 --resume) to the weights, losses and grasps of the uninterrupted run."""

import json

import numpy as np
import pytest

import vqgrasp

TINY = dict(model="ggcnn2", epochs=3, batch=2, crop=240, size=32, val_share=0.25, workers=1,
            seed=3)


@pytest.fixture(scope="module")
def whole(made, tmp_path_factory):
    """The uninterrupted run and what its progress callback was told."""
    told = []
    result = vqgrasp.train(tmp_path_factory.mktemp("whole") / "run", data=made / "data",
                           progress=told.append, **TINY)
    return result, told


def grasps_of(checkpoint, made):
    model = vqgrasp.load(checkpoint)
    rgb = vqgrasp.read_image(made / "data" / "01" / "pcd0101r.png")
    return model.predict(rgb)["quality"], model.detect(rgb, top_k=0).as_dicts()


def test_a_run_writes_train_rggcnn2s_folder_and_tells_every_epoch(whole, made, tool_json):
    result, told = whole
    assert result.finished and len(result.history) == 3
    assert sorted(p.name for p in result.dir.iterdir()) == [
        "best.safetensors", "history.json", "last.safetensors", "loss.png"]
    assert [(e.phase, e.epoch, e.epochs) for e in told] == [("grasp", i, 3) for i in (1, 2, 3)]
    assert [e.loss for e in told] == [e.loss for e in result.history]
    assert sorted(told[0].losses) == ["cos2", "quality", "sin2", "width"]
    assert sorted(told[0].validation) == ["val_accuracy", "val_ci_high", "val_ci_low"]
    history = json.loads((result.dir / "history.json").read_text())
    assert [e["mean_loss"] for e in history["epochs"]] == [e.loss for e in result.history]
    assert len(result.summary["validation_names"]) == 1
    # evaluate_iou reads the Python run as a train_rggcnn2 run: its held-out images.
    scored = tool_json("evaluate_iou", "--data", made / "data", "--checkpoint", result.dir)
    assert [r["id"] for r in scored["per_image"]] == vqgrasp.load(result.best_checkpoint).held_out


def test_precision_is_train_rggcnn2s(made, tmp_path):
    run = vqgrasp.train(tmp_path / "bf16", data=made / "data", precision="bf16",
                        **dict(TINY, epochs=1))
    recorded = json.loads(vqgrasp.load(run.checkpoint).metadata["train_options"])
    expected = "bf16" if vqgrasp.bf16_available() else None  # fp32 is not recorded
    assert recorded.get("precision") == expected, recorded
    with pytest.raises(ValueError, match="fp16"):
        vqgrasp.train(tmp_path / "fp16", data=made / "data", precision="fp16", **TINY)
    assert not (tmp_path / "fp16").exists()


def test_a_callback_that_returns_false_stops_a_run_that_resumes_to_the_same(whole, made, tmp_path):
    result, _ = whole
    out = tmp_path / "stopped"
    stopped = vqgrasp.train(out, data=made / "data", progress=lambda e: e.epoch < 2, **TINY)
    assert not stopped.finished and len(stopped.history) == 2
    told = []
    resumed = vqgrasp.train(out, resume=True, progress=told.append)
    assert resumed.finished and [e.epoch for e in told] == [3]
    assert [e.loss for e in resumed.history] == [e.loss for e in result.history]
    for name in ("last.safetensors", "best.safetensors"):
        maps, grasps = grasps_of(out / name, made)
        expected_maps, expected_grasps = grasps_of(result.dir / name, made)
        np.testing.assert_array_equal(maps, expected_maps)
        assert grasps == expected_grasps


def test_train_rggcnn2_resumes_a_run_the_callback_stopped(whole, made, tmp_path, tool_json):
    result, _ = whole
    out = tmp_path / "by_the_tool"
    vqgrasp.train(out, data=made / "data", progress=lambda e: False, **TINY)
    summary = tool_json("train_rggcnn2", "--resume", out)
    assert [e["mean_loss"] for e in summary["history"]] == [e.loss for e in result.history]
    np.testing.assert_array_equal(grasps_of(out / "best.safetensors", made)[0],
                                  grasps_of(result.best_checkpoint, made)[0])


def test_stop_after_and_an_exception_in_the_callback(made, tmp_path):
    out = tmp_path / "stop_after"
    assert len(vqgrasp.train(out, data=made / "data", stop_after=1, **TINY).history) == 1

    def fails(epoch):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        vqgrasp.train(tmp_path / "raised", data=made / "data", progress=fails, **TINY)
    assert (tmp_path / "raised" / "last.safetensors").exists(), "the epoch's files are kept"
    assert vqgrasp.train(tmp_path / "raised", resume=True).finished
    with pytest.raises(ValueError, match="epochs cannot be given with resume=True"):
        vqgrasp.train(out, resume=True, epochs=4)


def test_a_cascade_pretrains_first(made, tmp_path):
    told = []
    options = {"vqvae": {"hidden_channels": 16, "num_codes": 16, "code_dim": 8}}
    result = vqgrasp.train(tmp_path / "cascade", data=made / "data", model="rggcnn2",
                           options=options, pretrain_epochs=1, epochs=1, batch=2, crop=240,
                           size=32, val_share=0, workers=1, progress=told.append)
    assert [(e.phase, e.epoch) for e in told] == [("pretrain", 1), ("grasp", 1)]
    assert "reconstruction" in told[0].losses and told[0].validation is None
    assert (result.dir / "vqvae.safetensors").exists()
    assert vqgrasp.load(result.best_checkpoint).name == "rggcnn2"
