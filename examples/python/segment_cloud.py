#!/usr/bin/env python3
"""Segment a recorded point cloud into box obstacles and plot it.

  PYTHONPATH=build/python python3 examples/python/segment_cloud.py ../shared/data/pcl/table_scene_mug_stereo_textured.pcd --out out/py_segment

Writes segmentation.png (the picture `vsrrt segment --cloud` draws: points coloured by what they became,
boxes drawn) and top_view.png (the points seen from above the table, by label, drawn with numpy).
"""
import argparse
import os

import numpy as np

import vsrrt

COLOURS = {vsrrt.PointLabel.TABLE: (90, 90, 200), vsrrt.PointLabel.OBJECT: (230, 120, 30),
           vsrrt.PointLabel.NOISE: (150, 150, 150), vsrrt.PointLabel.BELOW_TABLE: (60, 60, 60)}


def top_view(points, labels, plane, size=600):
    """Points on the table's plane seen from above, a pixel per point, coloured by label."""
    n = plane.normal
    u = np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.9 else [0, 1.0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(n, u)
    p = points.reshape(-1, 3).astype(np.float64)
    keep = np.isfinite(p).all(axis=1)
    xy = np.stack([p @ u, p @ v], axis=1)[keep]
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    pixels = ((xy - lo) / (hi - lo).max() * (size - 1)).astype(int)
    image = np.full((size, size, 3), 255, dtype=np.uint8)
    for label, colour in COLOURS.items():
        mine = labels[keep] == int(label)
        image[pixels[mine, 1], pixels[mine, 0]] = colour
    return image


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("pcd", help="A PCD file (organized or not)")
    parser.add_argument("--out", default="out/py_segment")
    args = parser.parse_args()

    cloud = vsrrt.read_pcd(args.pcd)
    print(f"{args.pcd}: {cloud.width} x {cloud.height} points, {cloud.num_finite} finite, "
          f"colour {'yes' if cloud.rgb is not None else 'no'}")
    result = vsrrt.segment(cloud)  # in the camera's frame, as `vsrrt segment --cloud`
    print(f"status {result.status}, table {result.table_inliers} inliers, {len(result.obstacles)} obstacles, "
          f"{result.timings['total']:.1f} ms")
    for o in result.obstacles:
        print(f"  {o.name:10s} centre {np.round(o.center, 3)} size {np.round(o.size, 3)} [m]")

    os.makedirs(args.out, exist_ok=True)
    vsrrt.write_png(os.path.join(args.out, "segmentation.png"), vsrrt.draw_segmentation(cloud, result))
    vsrrt.write_png(os.path.join(args.out, "top_view.png"), top_view(cloud.points, result.labels, result.table_plane))
    print(f"-> {args.out}/segmentation.png, {args.out}/top_view.png")


if __name__ == "__main__":
    main()
