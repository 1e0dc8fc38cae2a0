"""Scene, Simulator and run_mission against the vsrrt program's outputs."""
import re

import numpy as np
import pytest

import vsrrt
from conftest import read_json

# Wall-clock measurements in run.json (they differ between any two runs); simulated times stay compared.
WALL_CLOCK_KEYS = {"time_ms", "planning_time_s", "simplify_time_s", "ik_time_s", "planning_stage_time_s",
                   "wall_time_s", "time_s", "step_time_ms", "elapsed_s"}


# ... and inside the stages' messages ("FastRRTConnect in 7.2 ms, ..."): a number of ms is a wall clock's.
WALL_CLOCK_IN_TEXT = re.compile(r"\b\d+(\.\d+)? ms\b")


def without_wall_clock(value):
    if isinstance(value, dict):
        return {k: without_wall_clock(v) for k, v in value.items() if k not in WALL_CLOCK_KEYS}
    if isinstance(value, list):
        return [without_wall_clock(v) for v in value]
    if isinstance(value, str):
        return WALL_CLOCK_IN_TEXT.sub("<ms>", value)
    return value


def differences(a, b, path=""):
    """Paths where two JSON values differ (for the failure message)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return [d for k in sorted(set(a) | set(b)) for d in differences(a.get(k), b.get(k), f"{path}/{k}")]
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in differences(x, y, f"{path}[{i}]")]
    return [] if a == b else [f"{path}: {a!r} != {b!r}"[:200]]


def test_run_mission_gives_the_cli_run_json(run_cli, tmp_path):
    cli = read_json(run_cli("run", "--seed", 3, "--quiet", "--no-report") / "run.json")
    run = vsrrt.run_mission(seed=3, out=str(tmp_path / "py"), report=False)
    assert run["status"] == "success" and run["success"]
    assert read_json(tmp_path / "py" / "run.json") == run
    diff = differences(without_wall_clock(run), without_wall_clock(cli))
    assert not diff, "\n".join(diff[:20])


def test_run_mission_bad_input():
    with pytest.raises(vsrrt.Error, match="NoSuchPlanner"):
        vsrrt.run_mission(seed=3, planner="NoSuchPlanner")
    with pytest.raises(vsrrt.Error, match="no_such_scene.yaml"):
        vsrrt.run_mission(scene="no_such_scene.yaml")


def test_scene_obstacles_are_the_cli_plan_inputs(run_cli):
    scene = vsrrt.Scene(seed=3)
    cli = read_json(run_cli("plan", "--seed", 3) / "plan.json")
    assert cli["num_obstacles"] == len(scene.obstacles())
    assert scene.source == cli["inputs"]["scene_source"] and scene.target == cli["inputs"]["target"]
    assert scene.obstacles()[0].name == "table"


def test_simulator_renders_and_ground_truth(run_cli):
    sim = vsrrt.Simulator(seed=3)
    rgb, depth = sim.render_pedestal()
    camera = sim.camera("pedestal")
    assert rgb.shape == (camera["height"], camera["width"], 3) and rgb.dtype == np.uint8
    assert depth.shape == (camera["height"], camera["width"]) and depth.dtype == np.float32
    assert np.isfinite(depth).mean() > 0.5 and np.nanmin(depth) > 0
    wrist = sim.render_wrist()
    assert wrist.shape == (sim.camera("wrist")["height"], sim.camera("wrist")["width"], 3)
    # The state at the start is the one `vsrrt render --seed 3` records.
    cli = read_json(run_cli("render", "--seed", 3) / "ground_truth.json")
    truth = sim.ground_truth()
    assert differences(truth, cli) == []


def test_simulator_joints_follow_targets():
    sim = vsrrt.Simulator()
    q0 = sim.joint_positions()
    target = q0.copy()
    target[sim.joint_names.index("left_s0")] += 0.2
    sim.set_joint_targets(target)
    t0 = sim.time
    sim.step(1.0)
    assert sim.time == pytest.approx(t0 + 1.0)
    np.testing.assert_allclose(sim.joint_positions(), target, atol=1e-3)
    sim.set_joint_positions({"left_s0": 0.0})
    assert sim.joint_positions()[sim.joint_names.index("left_s0")] == pytest.approx(0.0, abs=1e-9)
    assert sim.contacts() == 0
    with pytest.raises(vsrrt.Error, match="left_s0"):
        sim.set_joint_targets({"left_s0": 100.0})
    with pytest.raises(vsrrt.Error, match="q"):
        sim.set_joint_targets(np.zeros(3))
    with pytest.raises(vsrrt.Error, match="seconds"):
        sim.step(float("nan"))


def test_segment_pedestal_gives_the_cli_obstacles(run_cli):
    out = run_cli("segment", "--seed", 3)
    cli = read_json(out / "obstacles.json")
    sim = vsrrt.Simulator(seed=3)
    segmentation, cloud, metrics = sim.segment_pedestal()
    assert segmentation.ok and cloud.organized and len(cloud) == segmentation.num_points
    ours = segmentation.obstacles_dict("world")
    assert [o["name"] for o in ours["obstacles"]] == [o["name"] for o in cli["obstacles"]]
    for a, b in zip(ours["obstacles"], cli["obstacles"]):
        np.testing.assert_allclose(a["size"], b["size"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(a["pose"]["position"], b["pose"]["position"], rtol=0, atol=1e-9)
    cli_metrics = read_json(out / "metrics.json")
    for key in ("objects_total", "objects_matched", "mean_iou", "arm_points_left"):
        assert metrics[key] == cli_metrics[key]


def test_segment_in_the_world_from_a_depth_image():
    # segment() on the pedestal camera's depth, back-projected here, finds the scene's objects too.
    sim = vsrrt.Simulator(seed=3)
    _, depth = sim.render_pedestal(noise=False)
    camera = sim.camera("pedestal")
    v, u = np.mgrid[0:camera["height"], 0:camera["width"]]
    points = np.stack([(u - camera["cx"]) / camera["fx"] * depth, (v - camera["cy"]) / camera["fy"] * depth, depth],
                      axis=-1).astype(np.float32)
    result = vsrrt.segment(points, camera_pose=camera["true_pose"], robot=vsrrt.Robot.baxter(), q=sim.joint_positions())
    assert result.ok
    objects = [o for o in result.obstacles if o.kind == vsrrt.ObstacleKind.OBJECT]
    assert 1 <= len(objects) <= len(sim.scene.obstacles())
