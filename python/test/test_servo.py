"""Surf and match against `vsrrt match`, and the IBVS controller on the simulator."""
import numpy as np
import pytest

import vsrrt
from conftest import read_json


@pytest.fixture(scope="module")
def graffiti(shared_data):
    folder = shared_data / "oxford-graf"
    return folder / "graf1.png", folder / "graf2.png"


def test_surf_and_match_give_the_cli_matches(graffiti, run_cli):
    cli = read_json(run_cli("match", "--img1", graffiti[0], "--img2", graffiti[1], "--detector", "surf",
                            "--ratio", 0.7) / "matches.json")
    surf = vsrrt.Surf()
    k1, d1 = surf.detect_and_compute(vsrrt.read_image(str(graffiti[0])))
    k2, d2 = surf.detect_and_compute(vsrrt.read_image(str(graffiti[1])))
    assert k1.shape == (len(cli["keypoints1"]), 7) and d1.shape == (len(k1), 64) and d1.dtype == np.float32
    assert k2.shape[0] == len(cli["keypoints2"])
    np.testing.assert_array_equal(k1[:, 0], np.float32([k["x"] for k in cli["keypoints1"]]))
    np.testing.assert_array_equal(k1[:, 6], [k["laplacian_sign"] for k in cli["keypoints1"]])
    matches = vsrrt.match(d1, d2, ratio=0.7, keypoints1=k1, keypoints2=k2)
    assert matches.dtype == np.int32 and matches.shape == (len(cli["matches"]), 2)
    np.testing.assert_array_equal(matches, [[m["query"], m["train"]] for m in cli["matches"]])


def test_grey_and_rgb_give_the_same_features(graffiti):
    surf = vsrrt.Surf()
    rgb = vsrrt.read_image(str(graffiti[0]))
    grey = vsrrt.read_image(str(graffiti[0]), grey=True)
    assert grey.ndim == 2
    _, d_rgb = surf.detect_and_compute(rgb)
    _, d_grey = surf.detect_and_compute(grey)
    assert d_rgb.shape[0] > 100
    assert abs(d_rgb.shape[0] - d_grey.shape[0]) <= 0.02 * d_rgb.shape[0]


def test_match_without_keypoints_and_ratio(graffiti):
    surf = vsrrt.Surf()
    _, d1 = surf.detect_and_compute(vsrrt.read_image(str(graffiti[0])))
    loose = vsrrt.match(d1, d1, ratio=1.0)
    np.testing.assert_array_equal(loose[:, 0], loose[:, 1])  # every descriptor matches itself
    assert len(vsrrt.match(d1, d1[::-1].copy(), ratio=0.5)) <= len(loose)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda s: s.detect_and_compute(np.zeros((10, 10), dtype=np.float32)), "uint8"),
        (lambda s: s.detect_and_compute(np.zeros((10, 10, 4), dtype=np.uint8)), "shape"),
        (lambda s: s.detect_and_compute(np.zeros((0, 10), dtype=np.uint8)), "empty"),
        (lambda s: vsrrt.match(np.zeros((3, 64), np.float32), np.zeros((3, 64), np.float32), ratio=1.5), "ratio"),
        (lambda s: vsrrt.match(np.zeros((3, 64), np.float64), np.zeros((3, 64), np.float32)), "dtype"),
        (lambda s: vsrrt.Surf(n_octaves=0), "octave"),
    ],
)
def test_bad_input(call, message):
    with pytest.raises(vsrrt.Error, match=message):
        call(vsrrt.Surf())


def test_ibvs_controller_moves_towards_the_reference():
    # The reference from the camera a few mm from where the arm is: the controller's first steps reduce the
    # image error, and its joint velocities only move the chain's joints.
    robot = vsrrt.Robot.baxter()
    sim = vsrrt.Simulator(seed=3)
    scene = sim.scene
    q_goal = robot.ik(scene.tip_link, scene.goal_pose, seed=robot.positions(scene.initial_q)).q
    assert sim.settle(q_goal)
    reference = sim.render_wrist()
    camera = sim.camera("wrist")
    controller = vsrrt.IbvsController(reference, camera, robot)
    q_off = q_goal.copy()
    wrist = robot.joint_names.index("left_w1")
    q_off[wrist] += 0.02
    assert sim.settle(q_off)
    errors = []
    q = sim.joint_positions()
    for _ in range(10):
        q_dot, info = controller.step(sim.render_wrist(), q)
        errors.append(info["mean_error_px"])
        assert q_dot.shape == (robot.num_joints,)
        sim.settle(info["q_command"])
        q = sim.joint_positions()
        if info["finished"]:
            break
    assert errors[-1] < errors[0]
    with pytest.raises(vsrrt.Error, match="q"):
        controller.step(reference, np.zeros(3))


def test_ibvs_controller_gives_the_cli_joint_velocities(run_cli, tmp_path):
    # `vsrrt servo --seed 3` with every live image kept: the same reference, the same images and measured q
    # through vsrrt.IbvsController give the joint velocities the C++ servo loop commanded, step by step.
    config = tmp_path / "keep_all.yaml"
    config.write_text("max_frames_kept: 100000\n")
    out = run_cli("servo", "--seed", 3, "--config", config, "--save-reference", "--save-frames")
    cli = read_json(out / "servo.json")
    reference = read_json(out / "reference" / "reference.json")
    robot = vsrrt.Robot.baxter()
    params = dict(cli["params"]["servo"], control_period=cli["control_period_s"])  # rounded to physics steps
    controller = vsrrt.IbvsController(vsrrt.read_image(str(out / "reference" / "reference.png")),
                                      reference["intrinsics"], robot, params=params,
                                      mask=vsrrt.read_image(str(out / "reference" / "mask.png"), grey=True))
    arm = [robot.joint_names.index(name) for name in cli["arm_joints"]]
    others = [i for i in range(robot.num_joints) if i not in arm]

    def full(q_arm):
        q = np.zeros(robot.num_joints)
        q[arm] = q_arm
        return q

    controller.reset(full(cli["q_command_start"]))
    frames = sorted((out / "frames").glob("iteration_*.png"))
    assert cli["iterations"] == len(frames) == len(cli["q_dot"]) == len(cli["q_measured"]) > 3
    for k, frame in enumerate(frames):
        q_dot, info = controller.step(vsrrt.read_image(str(frame)), full(cli["q_measured"][k]))
        assert info["iteration"] == k + 1 and info["matches"] == cli["matches"][k]
        assert info["mean_error_px"] == pytest.approx(cli["error_px"][k], abs=1e-12)
        expected = np.array(cli["q_dot"][k]) if cli["q_dot"][k] else np.zeros(len(arm))
        np.testing.assert_allclose(q_dot[arm], expected, rtol=0, atol=1e-12)
        assert not q_dot[others].any()
    assert controller.finished and str(controller.status) == cli["controller_status"]
