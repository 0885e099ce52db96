"""Baxter().fk / ik and plan_grasp: the same poses, joints and trajectories as
baxter_kinematics and plan_grasp print with --json (to 1e-6), as numpy arrays."""

import json

import numpy as np
import pytest

import vqgrasp


def assert_close_json(mine, theirs, path="plan"):
    """Equal structure, strings and counts; numbers to 1e-6."""
    if isinstance(theirs, dict):
        assert mine.keys() == theirs.keys(), path
        for key in theirs:
            assert_close_json(mine[key], theirs[key], f"{path}.{key}")
    elif isinstance(theirs, list):
        assert len(mine) == len(theirs), path
        for i, (a, b) in enumerate(zip(mine, theirs)):
            assert_close_json(a, b, f"{path}[{i}]")
    elif isinstance(theirs, float):
        assert mine == pytest.approx(theirs, abs=1e-6), path
    else:
        assert mine == theirs, path


def test_fk_equals_baxter_kinematics(tool_json):
    for arm in ("left", "right"):
        baxter = vqgrasp.Baxter(arm)
        joints = baxter.neutral + np.array([0.1, -0.2, 0.3, 0.1, -0.1, 0.2, 0.3])
        theirs = tool_json("baxter_kinematics", "fk", "--arm", arm, "--joints",
                           ",".join(repr(float(q)) for q in joints))
        position, quaternion = baxter.fk(joints)
        np.testing.assert_allclose(position, theirs["position"], atol=1e-6)
        np.testing.assert_allclose(quaternion, theirs["orientation"], atol=1e-6)
        assert baxter.default_frame == theirs["frame"] == f"{arm}_gripper"
        assert baxter.joint_names == [f"{arm}_{j}" for j in ("s0", "s1", "e0", "e1", "w0", "w1", "w2")]
        assert (baxter.lower < baxter.upper).all()


def test_ik_equals_baxter_kinematics_and_reaches_the_pose(tool_json):
    baxter = vqgrasp.Baxter("left")
    theirs = tool_json("baxter_kinematics", "ik", "--position", "0.7,0.3,0.2", "--quaternion", "0,1,0,0")
    joints = baxter.ik([0.7, 0.3, 0.2], [0, 1, 0, 0])
    assert joints.shape == (7,)
    np.testing.assert_allclose(joints, theirs["joints"], atol=1e-6)
    position, _ = baxter.fk(joints)
    np.testing.assert_allclose(position, [0.7, 0.3, 0.2], atol=1e-4)
    with pytest.raises(ValueError, match="joint angles"):
        baxter.fk([0.0] * 6)
    with pytest.raises(ValueError):
        baxter.ik([3.0, 3.0, 3.0], [0, 1, 0, 0])  # beyond the arm's reach
    with pytest.raises(ValueError, match="left or right|arm"):
        vqgrasp.Baxter("middle")


@pytest.mark.parametrize("name", ["pcd0140", "pcd0100"])  # planned; refused by joint limits
def test_plan_grasp_equals_the_tool(released, cornell, made, tool, name):
    image, depth = cornell / f"{name}r.png", cornell / f"{name}d.tiff"
    done = tool("plan_grasp", "--image", image, "--depth", depth, "--checkpoint", released,
                "--mapping", made / "rigid.yaml", "--json", check=False)
    theirs = json.loads(done.stdout)
    plan = vqgrasp.plan_grasp(vqgrasp.load(released), vqgrasp.read_image(image),
                              vqgrasp.read_depth(depth), mapping=made / "rigid.yaml")
    assert plan.status == theirs["status"] and plan.reason == theirs["reason"]
    assert (done.returncode == 0) == plan.planned
    assert_close_json(plan.as_dict(), theirs)
    n = len(plan.phases)
    assert plan.times.shape == (n,) and plan.joints.shape == (n, 7) and plan.positions.shape == (n, 3)
    assert plan.gripper_closed.shape == (n,) and plan.gripper_closed.dtype == bool
    if plan.planned:
        assert n > 10 and plan.grasp.as_dict() == theirs["grasp"]
        assert plan.phases[0] == "home" and plan.gripper_closed.any()
        waypoints = theirs["plan"]["waypoints"]
        assert len(waypoints) == n
        assert plan.waypoints_csv().count("\n") == n + 1
    else:
        assert n == 0


def test_plan_grasp_without_depth_and_bad_arguments(released, cornell, made, tool_json):
    image = made / "data" / "01" / "pcd0100r.png"  # the RGB run needs no depth image
    model, rgb = vqgrasp.load(made / "rgb_run" / "best.safetensors"), vqgrasp.read_image(image)
    theirs = tool_json("plan_grasp", "--image", image, "--checkpoint", made / "rgb_run",
                       "--mapping", made / "rigid.yaml", "--table-distance", 1.05,
                       "--object-height", 0.05, "--rate", 5, "--min-quality", 0.01, check=False)
    plan = vqgrasp.plan_grasp(model, rgb, mapping=made / "rigid.yaml", table_distance=1.05,
                              object_height=0.05, rate=5, min_quality=0.01)
    assert_close_json(plan.as_dict(), theirs)
    assert plan.depth_m == pytest.approx(theirs["depth_m"], abs=1e-9)
    released_model = vqgrasp.load(released)
    depth = vqgrasp.read_depth(cornell / "pcd0140d.tiff")
    rgb = vqgrasp.read_image(cornell / "pcd0140r.png")
    with pytest.raises(OSError, match="missing.yaml"):
        vqgrasp.plan_grasp(released_model, rgb, depth, mapping=made / "missing.yaml")
    with pytest.raises(ValueError, match="camera"):
        vqgrasp.plan_grasp(released_model, rgb[:240], depth[:240], mapping=made / "rigid.yaml")
