"""PlanningScene and plan against `vsrrt plan`, the MoveIt readers, and bad input."""
import numpy as np
import pytest

import vsrrt
from conftest import read_json


@pytest.fixture(scope="module")
def robot():
    return vsrrt.Robot.baxter()


def plan_scene(robot, seed, **kwargs):
    """plan() on a scene's ground truth as `vsrrt plan --seed N` sets it up."""
    scene = vsrrt.Scene(seed=seed)
    planning = vsrrt.PlanningScene(robot)
    planning.set_obstacles(scene.obstacles())
    start = robot.positions(scene.initial_q)
    return vsrrt.plan(planning, start, goal_pose=scene.goal_pose, tip_link=scene.tip_link, seed=seed, **kwargs)


@pytest.mark.parametrize("planner", [None, "RRTConnect"])
def test_plan_gives_the_cli_path(robot, run_cli, planner):
    args = ["plan", "--seed", 3] + (["--planner", planner] if planner else [])
    cli = read_json(run_cli(*args) / "plan.json")
    result = plan_scene(robot, 3, planner=planner)
    assert result.status == vsrrt.PlanStatus.SUCCESS and result.ok
    assert result.planner == cli["planner"] == (planner or "FastRRTConnect")
    ours = result.to_dict()
    assert ours["joint_names"] == cli["joint_names"]
    np.testing.assert_array_equal(np.array(ours["waypoints"]), np.array(cli["waypoints"]))
    assert ours["path_length_rad"] == pytest.approx(cli["path_length_rad"], abs=1e-12)
    # The path array: full q, the group's columns are the waypoints, the others stay at the start.
    columns = [robot.joint_names.index(name) for name in cli["joint_names"]]
    np.testing.assert_array_equal(result.path[:, columns], np.array(cli["waypoints"]))
    assert result.path.shape == (len(cli["waypoints"]), robot.num_joints)
    assert result.planning_time_s > 0


def test_path_is_collision_free_and_reaches_the_goal(robot):
    scene = vsrrt.Scene(seed=3)
    planning = vsrrt.PlanningScene(robot)
    planning.set_obstacles(scene.obstacles())
    result = plan_scene(robot, 3, planner="RRTConnect")
    assert all(planning.is_collision_free(q) for q in result.path)
    np.testing.assert_allclose(robot.fk(scene.tip_link, result.path[-1]), scene.goal_pose, atol=1e-6)


def test_obstacles_from_segmentation_and_dicts(robot):
    scene = vsrrt.Scene(seed=3)
    start = robot.positions(scene.initial_q)
    planning = vsrrt.PlanningScene(robot)
    # A box on the straight line to the goal makes it take a detour; as a dict and as a CollisionObject.
    box = vsrrt.box("wall", [0.3, 0.02, 0.6], np.eye(4), padding=0.0)
    as_dict = box.to_dict()
    assert as_dict["name"] == "wall" and as_dict["type"] == "box"
    planning.set_obstacles([as_dict])
    assert [o.name for o in planning.obstacles] == ["wall"]
    planning.set_obstacles([box] + scene.obstacles())
    assert len(planning.obstacles) == 1 + len(scene.obstacles())
    planning.clear_obstacles()
    assert planning.obstacles == []
    assert planning.is_collision_free(start)
    with pytest.raises(vsrrt.Error, match="obstacles\\[0\\]"):
        planning.set_obstacles([{"name": "x", "type": "box", "size": [-1, 1, 1]}])
    with pytest.raises(vsrrt.Error, match="obstacles"):
        planning.set_obstacles(["not an obstacle"])


def test_goal_joints_and_statuses(robot):
    scene = vsrrt.Scene(seed=3)
    planning = vsrrt.PlanningScene(robot)
    planning.set_obstacles(scene.obstacles())
    start = robot.positions(scene.initial_q)
    result = vsrrt.plan(planning, start, goal_joints={"left_s0": 0.3, "left_e1": 1.0})
    assert result.ok
    final = dict(zip(robot.joint_names, result.path[-1]))
    assert final["left_s0"] == pytest.approx(0.3) and final["left_e1"] == pytest.approx(1.0)
    # A goal inside the table is a status, not an exception.
    inside = scene.goal_pose.copy()
    inside[2, 3] = scene.obstacles()[0].pose[2, 3]
    blocked = vsrrt.plan(planning, start, goal_pose=inside, tip_link=scene.tip_link)
    assert not blocked.ok and blocked.status != vsrrt.PlanStatus.SUCCESS and blocked.message


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"planner": "NoSuchPlanner"}, "NoSuchPlanner"),
        ({"start_nan": True}, "start"),
        ({"start_short": True}, "start"),
        ({"goal_pose": np.zeros((3, 3))}, "goal_pose"),
        ({"goal_pose": None}, "exactly one"),
        ({"group": "no_group"}, "no_group"),
    ],
)
def test_plan_bad_input(robot, kwargs, message):
    scene = vsrrt.Scene(seed=3)
    planning = vsrrt.PlanningScene(robot)
    start = robot.positions(scene.initial_q)
    if kwargs.pop("start_nan", False):
        start[3] = np.nan
    if kwargs.pop("start_short", False):
        start = start[:5]
    goal = kwargs.pop("goal_pose", scene.goal_pose)
    with pytest.raises(vsrrt.Error, match=message):
        vsrrt.plan(planning, start, goal_pose=goal, tip_link=scene.tip_link, **kwargs)


def test_planner_names():
    names = vsrrt.planner_names()
    assert "RRTConnect" in names and "FastRRTConnect" in names


# (folder, scene, request): a problem the sphere covers take, and one whose goal they refuse (arm against arm,
# 2 mm in the covers), which both the tool and plan() then solve on the exact link shapes.
MOVEIT_PROBLEMS = [("mbm-baxter", "medium_scene0007.yaml", "medium_request0007.yaml", False),
                   ("mbm-baxter/dev/bookshelf_tall_both_arms_easy_baxter", "scene0002.yaml", "request0002.yaml", True)]


@pytest.mark.parametrize("folder, scene_file, request_file, exact", MOVEIT_PROBLEMS)
def test_moveit_problem_gives_the_cli_path(shared_data, run_cli, folder, scene_file, request_file, exact):
    folder = shared_data / folder
    urdf, srdf = shared_data / "baxter" / "baxter.urdf", shared_data / "baxter" / "baxter.srdf"
    robot = vsrrt.Robot(str(urdf), str(srdf))
    request = vsrrt.load_moveit_request(str(folder / request_file))
    assert request.group in robot.groups and request.goal
    planning = vsrrt.PlanningScene(robot)
    planning.load_moveit(str(folder / scene_file))
    assert len(planning.obstacles) > 0
    start = request.start_positions(robot, planning.robot_state)
    assert planning.is_collision_free(start)
    result = vsrrt.plan(planning, start, goal_joints=request.goal, group=request.group,
                        params=request.planner_params())
    assert result.ok, result.message
    assert result.used_exact_geometry == exact
    assert ("the spheres refused it" in result.message) == exact
    if not exact:  # (is_collision_free asks the sphere covers, which refuse the exact path's goal)
        assert all(planning.is_collision_free(q) for q in result.path)
    final = dict(zip(robot.joint_names, result.path[-1]))
    for name, value in request.goal.items():
        if name in final:
            assert final[name] == pytest.approx(value, abs=1e-6)
    cli = read_json(run_cli("plan", "--urdf", urdf, "--srdf", srdf, "--moveit-scene", folder / scene_file,
                            "--moveit-request", folder / request_file) / "plan.json")
    assert cli["status"] == "success" and cli["group"] == result.group and cli["planner"] == result.planner
    assert cli["message"] == result.message
    assert cli["params"]["collision"]["exact_confirmation"] == ("all" if exact else "none")
    ours = result.to_dict()
    assert ours["joint_names"] == cli["joint_names"]
    # The planner's path is the tool's; simplification runs under a wall-clock budget (simplify_time_s 0.1 s),
    # which a loaded machine can cut short on these bookshelf paths (seen once under load 10): compare its ends.
    np.testing.assert_array_equal(np.array(ours["raw_waypoints"]), np.array(cli["raw_waypoints"]))
    np.testing.assert_array_equal(np.array(ours["waypoints"])[[0, -1]], np.array(cli["waypoints"])[[0, -1]])
