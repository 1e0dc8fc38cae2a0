"""Robot: FK against the Jacobian (finite differences), IK round trips, the description, bad input."""
import numpy as np
import pytest

import vsrrt


@pytest.fixture(scope="module")
def robot():
    return vsrrt.Robot.baxter()


def random_q(robot, rng):
    return rng.uniform(np.maximum(robot.lower, -3), np.minimum(robot.upper, 3))


def test_description(robot):
    assert robot.num_joints == len(robot.joint_names) == robot.lower.shape[0]
    assert (robot.lower <= robot.upper).all()
    assert robot.planning_group in robot.groups
    assert robot.camera_link in robot.link_names
    q = robot.positions({robot.joint_names[2]: 0.5}, fill=0.1)
    assert q[2] == 0.5 and q[0] == 0.1


def test_fk_is_a_rigid_pose_and_base_relative(robot):
    q = random_q(robot, np.random.default_rng(1))
    X = robot.fk(robot.camera_link, q)
    assert X.shape == (4, 4)
    np.testing.assert_allclose(X[:3, :3] @ X[:3, :3].T, np.eye(3), atol=1e-12)
    base = robot.link_names[3]
    np.testing.assert_allclose(robot.fk(robot.camera_link, q, base=base),
                               np.linalg.inv(robot.fk(base, q)) @ X, atol=1e-12)


def test_jacobian_matches_finite_differences(robot):
    rng = np.random.default_rng(2)
    link = robot.camera_link
    for _ in range(3):
        q = random_q(robot, rng)
        J = robot.jacobian(link, q)
        assert J.shape == (6, robot.num_joints)
        h = 1e-6
        for k in range(robot.num_joints):
            dq = np.zeros(robot.num_joints)
            dq[k] = h
            Xp, Xm = robot.fk(link, q + dq), robot.fk(link, q - dq)
            v = (Xp[:3, 3] - Xm[:3, 3]) / (2 * h)
            dR = (Xp[:3, :3] - Xm[:3, :3]) / (2 * h) @ robot.fk(link, q)[:3, :3].T
            w = np.array([dR[2, 1], dR[0, 2], dR[1, 0]])
            np.testing.assert_allclose(J[:3, k], v, atol=1e-6)
            np.testing.assert_allclose(J[3:, k], w, atol=1e-6)


def test_ik_round_trip(robot):
    rng = np.random.default_rng(3)
    link = robot.camera_link
    q_true = random_q(robot, rng)
    target = robot.fk(link, q_true)
    result = robot.ik(link, target)
    assert result.ok and result.status == vsrrt.IkStatus.SUCCESS
    assert result.q.shape == (robot.num_joints,)
    np.testing.assert_allclose(robot.fk(link, result.q), target, atol=1e-7)
    # A seed keeps the joints off the chain where it has them.
    seeded = robot.ik(link, target, seed=q_true)
    assert seeded.ok
    np.testing.assert_allclose(robot.fk(link, seeded.q), target, atol=1e-7)
    off_chain = np.abs(robot.jacobian(link, q_true)).sum(axis=0) == 0
    np.testing.assert_array_equal(seeded.q[off_chain], q_true[off_chain])
    far = target.copy()
    far[:3, 3] += [10, 0, 0]
    assert not robot.ik(link, far).ok


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda r: r.fk("no_link", np.zeros(r.num_joints)), "no_link"),
        (lambda r: r.fk(r.camera_link, np.zeros(3)), "q"),
        (lambda r: r.fk(r.camera_link, np.full(r.num_joints, np.nan)), "q"),
        (lambda r: r.fk(r.camera_link, np.zeros(r.num_joints, dtype=complex)), "dtype"),
        (lambda r: r.ik(r.camera_link, np.eye(3)), "pose"),
        (lambda r: r.ik(r.camera_link, 2 * np.eye(4)), "pose"),
        (lambda r: r.positions({"no_joint": 1.0}), "no_joint"),
        (lambda r: vsrrt.Robot("no_such.urdf"), "no_such.urdf"),
    ],
)
def test_bad_input(robot, call, message):
    with pytest.raises(vsrrt.Error, match=message):
        call(robot)


def test_robot_from_files(shared_data):
    r = vsrrt.Robot(str(shared_data / "baxter" / "baxter.urdf"), str(shared_data / "baxter" / "baxter.srdf"))
    assert "left_arm" in r.groups and r.planning_group == ""
    bare = vsrrt.Robot(str(shared_data / "baxter" / "baxter.urdf"), srdf=None)
    assert bare.groups == [] and bare.srdf_path == "" and bare.num_joints == r.num_joints
