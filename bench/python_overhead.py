#!/usr/bin/env python3
"""What a Python call of vsrrt.segment and vsrrt.plan costs over the same C++ call (issue 14: within 5 %).

Times one call from Python, then one call of the same C++ function timed inside the module
(vsrrt._vsrrt._cpp_segment_seconds / _cpp_plan_seconds: no Python in the timed part), alternating call by
call so that both see the same machine load; the figure is median(python) / median(C++) - 1. Run pinned to
one core, e.g.

  PYTHONPATH=build/python taskset -c 0 python3 bench/python_overhead.py --pcd ../shared/data/pcl/table_scene_mug_stereo_textured.pcd

Prints one line per case and, with --json FILE, writes the figures there (docs/BENCHMARKS.md quotes them).
"""
import argparse
import json
import statistics
import time

import vsrrt


def compare(name, python_call, cpp_seconds, calls):
    """Median seconds of one Python call and of one C++ call (timed inside C++), alternating call by call so
    that load spikes of a shared machine hit both alike; medians ignore the spikes."""
    python_call()  # warm up both (caches, allocators)
    cpp_seconds(1)
    py_times, cpp_times = [], []
    for _ in range(calls):
        t0 = time.perf_counter()
        python_call()
        py_times.append(time.perf_counter() - t0)
        cpp_times.append(cpp_seconds(1))
    py, cpp = statistics.median(py_times), statistics.median(cpp_times)
    # Also the median of each call's ratio to the C++ call right after it (load that drifts over the run
    # cancels in the pair).
    paired = statistics.median(p / c for p, c in zip(py_times, cpp_times)) - 1
    row = {"case": name, "python_s": py, "cpp_s": cpp, "overhead": py / cpp - 1, "overhead_us": 1e6 * (py - cpp),
           "paired_overhead": paired, "calls": calls}
    print(f"{name:36s} python {1e3 * py:8.4f} ms  C++ {1e3 * cpp:8.4f} ms  overhead {100 * row['overhead']:+6.2f} % "
          f"({row['overhead_us']:+7.1f} us per call, median of {calls}; paired {100 * paired:+6.2f} %)")
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pcd", required=True, help="An organized PCD file (the segment case)")
    parser.add_argument("--seed", type=int, default=3, help="The scene of the plan case (as vsrrt plan --seed)")
    parser.add_argument("--calls", type=float, default=1.0, help="Scale the number of calls of each case")
    parser.add_argument("--json", help="Write the figures here")
    args = parser.parse_args()
    rows = []

    cloud = vsrrt.read_pcd(args.pcd)
    points = cloud.points.copy()
    calls = lambda n: max(1, int(n * args.calls))
    rows.append(compare("segment(PointCloud)", lambda: vsrrt.segment(cloud),
                        lambda n: vsrrt._vsrrt._cpp_segment_seconds(cloud, None, n), calls(300)))
    # The C++ call reads the same buffer (alternating between two 3.7 MB clouds would charge cache misses to
    # whichever side reads the colder one).
    rows.append(compare("segment(numpy float32 (H, W, 3))", lambda: vsrrt.segment(points),
                        lambda n: vsrrt._vsrrt._cpp_segment_seconds(points, None, n), calls(300)))

    robot = vsrrt.Robot.baxter()
    scene = vsrrt.Scene(seed=args.seed)
    planning = vsrrt.PlanningScene(robot)
    planning.set_obstacles(scene.obstacles())
    start = robot.positions(scene.initial_q)
    for planner, n in (("FastRRTConnect", 2000), ("RRTConnect", 1000)):
        call = lambda p=planner: vsrrt.plan(planning, start, goal_pose=scene.goal_pose, tip_link=scene.tip_link,
                                            planner=p, seed=args.seed)
        cpp = lambda n, p=planner: vsrrt._vsrrt._cpp_plan_seconds(planning, start, scene.goal_pose, p, args.seed,
                                                           scene.tip_link, n)
        rows.append(compare(f"plan({planner}, seed {args.seed})", call, cpp, calls(n)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2)


if __name__ == "__main__":
    main()
