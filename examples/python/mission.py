#!/usr/bin/env python3
"""The whole mission on a few random tabletops, and its numbers.

  PYTHONPATH=build/python python3 examples/python/mission.py --seeds 0 1 2 3 --out out/py_missions

Runs what `vsrrt run --seed N` runs (sense, plan, execute open-loop, servo, score) for each seed, writes each
run's run.json and report.html under --out/seed_N, and prints a table: status, obstacles, planning time,
the open-loop error the servo removes, the final error, collisions.
"""
import argparse
import os
import statistics

import vsrrt


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[3])
    parser.add_argument("--planner", default=None, help="Default: FastRRTConnect")
    parser.add_argument("--out", default="out/py_missions")
    args = parser.parse_args()

    print(f"{'seed':>4} {'status':<28} {'obst':>4} {'plan ms':>8} {'open loop mm':>12} {'final mm':>9} "
          f"{'final deg':>9} {'servo':>5} {'coll':>4}")
    finals = []
    for seed in args.seeds:
        run = vsrrt.run_mission(seed=seed, planner=args.planner, out=os.path.join(args.out, f"seed_{seed}"))
        plan_ms = 1e3 * run["planning_time_s"] if run["planning_time_s"] is not None else float("nan")
        print(f"{seed:>4} {run['status'][:28]:<28} {run['obstacles_detected'] or 0:>4} {plan_ms:>8.2f} "
              f"{run['open_loop_position_error_mm'] or float('nan'):>12.2f} "
              f"{run['final_position_error_mm'] or float('nan'):>9.2f} "
              f"{run['final_orientation_error_deg'] or float('nan'):>9.3f} {run['servo_iterations'] or 0:>5} "
              f"{run['collisions']:>4}")
        if run["success"]:
            finals.append(run["final_position_error_mm"])
    print(f"{len(finals)}/{len(args.seeds)} succeeded" +
          (f", median final error {statistics.median(finals):.2f} mm" if finals else "") + f" -> {args.out}")


if __name__ == "__main__":
    main()
