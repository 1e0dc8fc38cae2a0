#!/usr/bin/env python3
"""The true wrist camera's position error against simulated time from the start of execution, for run.json
files (execution.error_history, then servo_history), as one SVG (log y axis).
Usage: error_vs_time_svg.py OUT.svg LABEL=run.json [LABEL=run.json ...]"""
import json
import math
import sys


def curve(run):
    t = list(run["execution"]["error_history"]["time_s"])
    e = list(run["execution"]["error_history"]["position_error_mm"])
    h = run.get("servo_history") or {}
    t += [x for x in h.get("time_s", []) if x is not None]
    e += h.get("position_error_mm", [])[: len(t) - len(e)]
    return [(a, b) for a, b in zip(t, e) if b is not None and b > 0]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, series = sys.argv[1], []
    for arg in sys.argv[2:]:
        label, path = arg.split("=", 1)
        with open(path) as f:
            run = json.load(f)
        series.append((label, curve(run), run.get("time_to_converge_s")))
    W, H, L, R, T, B = 720, 400, 70, 20, 20, 50
    t_max = max(p[0] for _, c, _ in series for p in c)
    e_all = [p[1] for _, c, _ in series for p in c]
    lo, hi = math.floor(math.log10(max(min(e_all), 1e-2))), math.ceil(math.log10(max(e_all)))
    x = lambda t: L + (W - L - R) * t / t_max
    y = lambda e: T + (H - T - B) * (hi - math.log10(max(e, 10 ** lo))) / (hi - lo)
    colors = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]
    s = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>']
    for k in range(lo, hi + 1):
        s.append(f'<line x1="{L}" x2="{W-R}" y1="{y(10**k):.1f}" y2="{y(10**k):.1f}" stroke="#ddd"/>')
        s.append(f'<text x="{L-6}" y="{y(10**k)+4:.1f}" text-anchor="end">{10**k:g}</text>')
    step = max(1, round(t_max / 8))
    for i in range(0, int(t_max) + 1, step):
        s.append(f'<text x="{x(i):.1f}" y="{H-B+16}" text-anchor="middle">{i}</text>')
    s.append(f'<text x="{(L+W-R)/2}" y="{H-10}" text-anchor="middle">simulated time since the start of execution [s]</text>')
    s.append(f'<text x="16" y="{(T+H-B)/2}" transform="rotate(-90 16 {(T+H-B)/2})" text-anchor="middle">true camera position error [mm]</text>')
    for i, (label, c, ttc) in enumerate(series):
        pts = " ".join(f"{x(t):.1f},{y(e):.1f}" for t, e in c)
        col = colors[i % len(colors)]
        s.append(f'<polyline fill="none" stroke="{col}" stroke-width="1.5" points="{pts}"/>')
        note = f" (converged at {ttc:.2f} s)" if ttc else ""
        s.append(f'<text x="{W-R-8}" y="{T+16+16*i}" text-anchor="end" fill="{col}">{label}{note}</text>')
    s.append("</svg>")
    with open(out, "w") as f:
        f.write("\n".join(s) + "\n")


if __name__ == "__main__":
    main()
