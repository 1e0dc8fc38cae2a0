#!/usr/bin/env python3
"""Perceive a simulated table with the pedestal depth camera, then plan the wrist camera to its goal around
the boxes perception found.

  PYTHONPATH=build/python python3 examples/python/plan_around.py --seed 3 --out out/py_plan

Prints the obstacles and the plan, checks the path against the scene's ground truth too, and writes
path.json (the waypoints by joint name).
"""
import argparse
import json
import os

import numpy as np

import vsrrt


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seed", type=int, default=3, help="The random tabletop (as vsrrt ... --seed)")
    parser.add_argument("--planner", default="FastRRTConnect", help="FastRRTConnect, RRTConnect, RRTstar, ...")
    parser.add_argument("--out", default="out/py_plan")
    args = parser.parse_args()

    robot = vsrrt.Robot.baxter()
    sim = vsrrt.Simulator(seed=args.seed)
    scene = sim.scene
    segmentation, _, metrics = sim.segment_pedestal()
    print(f"{scene.source}: {len(segmentation.obstacles)} obstacles seen, {metrics['objects_matched']}/"
          f"{metrics['objects_total']} objects matched (mean IoU {metrics['mean_iou']:.2f})")

    planning = vsrrt.PlanningScene(robot)
    planning.set_obstacles(segmentation.obstacles)
    start = sim.joint_positions()
    result = vsrrt.plan(planning, start, goal_pose=scene.goal_pose, tip_link=scene.tip_link, planner=args.planner,
                        seed=args.seed)
    print(f"{result.planner}: {result.status}, {len(result.path)} waypoints, {result.path_length_rad:.3f} rad, "
          f"end effector {result.ee_path_length_m:.3f} m, planning {1e3 * result.planning_time_s:.2f} ms")
    if not result.ok:
        print(f"  {result.message}")
        return 1

    # The path against what is really there (the scene's ground truth, not what perception saw).
    truth = vsrrt.PlanningScene(robot)
    truth.set_obstacles(scene.obstacles())
    free = all(truth.is_collision_free(q) for q in result.path)
    error = np.linalg.norm(robot.fk(scene.tip_link, result.path[-1])[:3, 3] - scene.goal_pose[:3, 3])
    print(f"  waypoints free in the ground truth: {free}; goal reached to {1e3 * error:.3f} mm (nominal model)")

    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "path.json"), "w") as f:
        json.dump({"joint_names": robot.joint_names, "path": result.path.tolist(), "plan": result.to_dict()}, f)
    print(f"-> {args.out}/path.json")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
