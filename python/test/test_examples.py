"""The examples in examples/python run and say what they should."""
import os
import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"


def run(script, *args):
    done = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], capture_output=True, text=True,
                          env=dict(os.environ))
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def test_segment_cloud(shared_data, tmp_path):
    out = run("segment_cloud.py", shared_data / "pcl" / "table_scene_mug_stereo_textured.pcd", "--out", tmp_path)
    assert "status ok" in out and "table" in out
    assert (tmp_path / "segmentation.png").stat().st_size > 0 and (tmp_path / "top_view.png").stat().st_size > 0


def test_plan_around(tmp_path):
    out = run("plan_around.py", "--seed", 3, "--out", tmp_path)
    assert "success" in out and "free in the ground truth: True" in out
    assert (tmp_path / "path.json").exists()


@pytest.mark.parametrize("seeds", [[3]])
def test_mission(tmp_path, seeds):
    out = run("mission.py", "--seeds", *seeds, "--out", tmp_path)
    assert "1/1 succeeded" in out
    assert (tmp_path / "seed_3" / "run.json").exists() and (tmp_path / "seed_3" / "report.html").exists()
