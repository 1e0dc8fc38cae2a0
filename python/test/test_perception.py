"""read_pcd and segment against `vsrrt segment --cloud`, and their checks of bad input."""
import numpy as np
import pytest

import vsrrt
from conftest import read_json


@pytest.fixture(scope="module")
def mug(shared_data):
    return shared_data / "pcl" / "table_scene_mug_stereo_textured.pcd"


def test_read_pcd_organized_with_colour(mug):
    cloud = vsrrt.read_pcd(str(mug))
    assert cloud.organized
    assert cloud.points.shape == (480, 640, 3) and cloud.points.dtype == np.float32
    assert cloud.rgb.shape == (480, 640, 3) and cloud.rgb.dtype == np.uint8
    assert cloud.labels is None
    # Views of the cloud's own buffer: no copy, and np.asarray gives the same memory.
    assert np.shares_memory(cloud.points, np.asarray(cloud))
    assert len(cloud) == 480 * 640
    assert cloud.num_finite == np.isfinite(cloud.points).all(axis=2).sum()


def test_read_pcd_labels(shared_data):
    cloud = vsrrt.read_pcd(str(shared_data / "mosd" / "learn0.pcd"))
    assert cloud.labels is not None and cloud.labels.dtype == np.uint32
    assert cloud.labels.shape == cloud.points.shape[:-1]


def test_read_pcd_missing_file():
    with pytest.raises(vsrrt.Error, match="no_such.pcd"):
        vsrrt.read_pcd("no_such.pcd")


def test_segment_gives_the_cli_obstacles(mug, run_cli):
    out = run_cli("segment", "--cloud", mug)
    cli = read_json(out / "obstacles.json")
    cloud = vsrrt.read_pcd(str(mug))
    for points in (cloud, cloud.points, cloud.points.astype(np.float64)):
        result = vsrrt.segment(points)
        assert result.status == vsrrt.SegmentationStatus.OK and result.ok
        ours = result.obstacles_dict("camera")
        assert ours["status"] == cli["status"] == "ok"
        assert len(ours["obstacles"]) == len(cli["obstacles"]) >= 2
        for a, b in zip(ours["obstacles"], cli["obstacles"]):
            assert a["name"] == b["name"] and a["kind"] == b["kind"]
            np.testing.assert_allclose(a["size"], b["size"], rtol=0, atol=1e-9)
            np.testing.assert_allclose(a["pose"]["position"], b["pose"]["position"], rtol=0, atol=1e-9)
    # The summary as segmentation.json has it (times aside).
    summary = read_json(out / "segmentation.json")
    ours = vsrrt.segment(cloud).to_dict()
    assert ours["table_inliers"] == summary["table_inliers"]
    assert ours["num_points"] == summary["num_points"]


def test_segmentation_fields(mug):
    cloud = vsrrt.read_pcd(str(mug))
    r = vsrrt.segment(cloud)
    table = r.obstacles[0]
    assert table.kind == vsrrt.ObstacleKind.TABLE and table.name == "table"
    assert table.center.shape == (3,) and table.size.shape == (3,) and table.rotation.shape == (3, 3)
    np.testing.assert_allclose(table.rotation @ table.rotation.T, np.eye(3), atol=1e-9)
    np.testing.assert_allclose(table.pose[:3, 3], table.center)
    assert abs(np.linalg.norm(r.table_plane.normal) - 1) < 1e-9
    assert r.labels.shape == (len(cloud),) and r.cluster.shape == (len(cloud),)
    assert (r.labels == int(vsrrt.PointLabel.TABLE)).sum() == r.table_inliers
    assert {"total", "plane", "cluster"} <= set(r.timings)
    objects = [o for o in r.obstacles if o.kind == vsrrt.ObstacleKind.OBJECT]
    assert [int(o.id) for o in objects] == list(range(1, len(objects) + 1))


def test_segment_in_the_world_equals_the_moved_cloud(mug):
    # camera_pose moves the points into the world first: the same as moving them by hand.
    cloud = vsrrt.read_pcd(str(mug))
    X = np.eye(4)
    X[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    X[:3, 3] = [0.5, -0.2, 0.1]
    params = vsrrt.segmentation_params("camera")
    a = vsrrt.segment(cloud, params=params, camera_pose=X)
    moved = cloud.points @ X[:3, :3].T.astype(np.float32) + X[:3, 3].astype(np.float32)
    b = vsrrt.segment(moved, params=params)
    assert a.ok and b.ok and len(a.obstacles) == len(b.obstacles)
    for oa, ob in zip(a.obstacles, b.obstacles):
        np.testing.assert_allclose(oa.center, ob.center, atol=1e-4)


def test_segment_params_from_a_dict(mug):
    cloud = vsrrt.read_pcd(str(mug))
    strict = vsrrt.segment(cloud, params={"plane": {"min_inliers": 10**7}})
    assert strict.status == vsrrt.SegmentationStatus.NO_PLANE and not strict.ok and strict.message
    with pytest.raises(vsrrt.Error, match="no_such_field"):
        vsrrt.segment(cloud, params={"no_such_field": 1})


@pytest.mark.parametrize(
    "points, message",
    [
        (np.zeros((10, 3), dtype=np.int32), "dtype"),
        (np.zeros((10, 4), dtype=np.float32), "shape"),
        (np.zeros((2, 3, 4, 3), dtype=np.float32), "shape"),
        (np.full((10, 3), np.inf, dtype=np.float32), "infinite"),
        ("points.pcd", "float32"),
    ],
)
def test_segment_bad_input(points, message):
    with pytest.raises(vsrrt.Error, match=message):
        vsrrt.segment(points)
    assert issubclass(vsrrt.Error, ValueError)


def test_segment_empty_and_nan_clouds_are_statuses():
    assert vsrrt.segment(np.full((20, 3), np.nan, dtype=np.float32)).status == vsrrt.SegmentationStatus.EMPTY_CLOUD
    bad_pose = np.eye(4)
    bad_pose[0, 0] = np.nan
    with pytest.raises(vsrrt.Error, match="camera_pose"):
        vsrrt.segment(np.zeros((20, 3), dtype=np.float32), camera_pose=bad_pose)


def test_draw_segmentation(mug):
    cloud = vsrrt.read_pcd(str(mug))
    image = vsrrt.draw_segmentation(cloud, vsrrt.segment(cloud))
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3


def test_segment_reads_the_array_in_place_and_refuses_one_infinite_point(mug):
    cloud = vsrrt.read_pcd(str(mug))
    points = cloud.points.copy()
    expected = vsrrt.segment(cloud).obstacles_dict("camera")
    assert vsrrt.segment(np.asarray(cloud)).obstacles_dict("camera") == expected  # the cloud's own buffer
    # An infinite coordinate anywhere (here a point the camera saw, after segmentation would keep it INVALID),
    # with or without camera_pose, names the point; the caller's array is left as it was.
    points[100, 200] = [0.1, np.inf, 0.5]
    before = points.copy()
    with pytest.raises(vsrrt.Error, match=f"point {100 * 640 + 200} has an infinite"):
        vsrrt.segment(points)
    with pytest.raises(vsrrt.Error, match="infinite"):
        vsrrt.segment(points, camera_pose=np.eye(4))
    np.testing.assert_array_equal(points, before)
