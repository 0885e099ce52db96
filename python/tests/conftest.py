"""pytest fixtures of the vqgrasp suite: the shared inputs (fixtures.py) and the tools."""

import pathlib

import pytest

import fixtures


@pytest.fixture(scope="session")
def made():
    """The fixture folder: data/, rgb_run/, rgbd_run/, rigid.yaml, ggcnn2_released.safetensors."""
    return fixtures.make()


@pytest.fixture(scope="session")
def released(made):
    """dougsm/ggcnn's GG-CNN2 as imported by import_checkpoint (skips without shared data)."""
    path = made / "ggcnn2_released.safetensors"
    if not path.exists():
        pytest.skip(f"no released network {fixtures.RELEASED_GGCNN2} (shared data)")
    return path


@pytest.fixture(scope="session")
def cornell():
    """The real Cornell folder of shared data (skips without it)."""
    if not fixtures.CORNELL.exists():
        pytest.skip(f"no real Cornell samples at {fixtures.CORNELL} (shared data)")
    return fixtures.CORNELL


@pytest.fixture
def tool():
    return fixtures.tool


@pytest.fixture
def tool_json():
    return fixtures.tool_json


def snapshot(folder):
    """Every file under `folder` with its bytes: what a refused call must leave as it was."""
    folder = pathlib.Path(folder)
    return {str(p): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}
