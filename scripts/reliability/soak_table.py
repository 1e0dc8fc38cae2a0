#!/usr/bin/env python3
"""The soak's table (docs/RELIABILITY.md) from a `vsrrt batch` summary.json: counts, peak memory,
wall time, and the failed runs grouped by cause (the stage and its status without the numbers)."""
import collections
import json
import re
import sys


def cause(run):
    """A failed run's cause: its status with numbers and quoted names replaced, so like failures group."""
    status = run["status"]
    status = re.sub(r"'[^']*'", "'…'", status)
    status = re.sub(r"-?\d+(\.\d+)?(e-?\d+)?", "N", status)
    return status[:120]


def main(path):
    s = json.load(open(path))
    runs = s["per_run"]
    rss = sorted(r["peak_rss_mb"] for r in runs if r.get("peak_rss_mb") is not None)
    named = sum(1 for r in runs if r["has_record"] and r["status"])
    d = s["distributions"]
    print(f"| quantity | value |\n|---|---|")
    print(f"| runs | {s['runs']} of {s['seeds_requested']} requested (jobs {s['jobs']}) |")
    print(f"| succeeded | {s['succeeded']} ({100 * s['success_rate']:.1f} %) |")
    print(f"| a named status in run.json | {named} |")
    print(f"| crashed (no record, not exit 3) | {s['crashed']} |")
    print(f"| internal errors (exit 3) | {s['internal_errors']} |")
    print(f"| collisions | {s['total_collisions']} in {s['runs_with_collisions']} run(s), "
          f"{s['runs_collisions_unknown']} unknown |")
    if rss:
        # The same percentile as the batch summary's (vsrrt/common/statistics.h: linear interpolation
        # between order statistics, NumPy's default).
        def p(q):
            x = q * (len(rss) - 1)
            i = int(x)
            return rss[i] if i + 1 >= len(rss) else rss[i] + (x - i) * (rss[i + 1] - rss[i])
        print(f"| peak memory per run [MB] | median {p(0.5):.0f}, p90 {p(0.9):.0f}, max {rss[-1]:.0f} |")
    w = d["wall_time_s"]
    print(f"| wall time per run [s] | median {w['p50']:.2f}, p90 {w['p90']:.2f}, max {w['max']:.2f} |")
    print(f"| batch wall time | {s['batch_wall_time_s'] / 60:.1f} min |")
    fp = d["final_position_error_mm"]
    print(f"| final position error [mm] | median {fp['p50']:.3f}, p90 {fp['p90']:.3f}, max {fp['max']:.3f} |")
    print(f"| targets met | {s['targets_met']} |")
    groups = collections.defaultdict(list)
    verdicts = {f["seed"]: f for f in s["failures"]}
    for r in runs:
        if not r["succeeded"]:
            f = verdicts.get(r["seed"], {})
            groups[(f.get("failure", r["status"]), cause(r))].append(r["seed"])
    if groups:
        print("\n| failure | cause | runs | seeds |\n|---|---|---:|---|")
        for (failure, why), seeds in sorted(groups.items(), key=lambda kv: -len(kv[1])):
            shown = ", ".join(map(str, seeds[:8])) + (", …" if len(seeds) > 8 else "")
            print(f"| {failure} | {why.replace('|', '/')} | {len(seeds)} | {shown} |")


if __name__ == "__main__":
    main(sys.argv[1])
