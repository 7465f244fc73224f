"""Fixtures of the Python API's tests: short episodes of a shipped layout, and
the paths CTest passes (WIRE_BIN: the wire binary)."""
import os
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def short_scenario(tmp_dir, duration=40, onset=(5, 25), release=(0, 30), name="short.yaml"):
    """layout-a-2x4 cut to `duration` s, its meshes found from tmp_dir."""
    text = (ROOT / "scenarios" / "layout-a-2x4.yaml").read_text()
    text = text.replace("../assets/", str(ROOT / "assets") + "/")
    text = re.sub(r"duration: 300", f"duration: {duration}", text)
    text = re.sub(r"onset: \[10, 180\]", f"onset: [{onset[0]}, {onset[1]}]", text)
    text = re.sub(r"release: \[0, 240\]", f"release: [{release[0]}, {release[1]}]", text)
    path = pathlib.Path(tmp_dir) / name
    path.write_text(text)
    return path


@pytest.fixture(scope="session")
def scenario(tmp_path_factory):
    return short_scenario(tmp_path_factory.mktemp("scenario"))


@pytest.fixture(scope="session")
def wire_bin():
    path = os.environ.get("WIRE_BIN", str(ROOT / "build" / "wire"))
    if not os.access(path, os.X_OK):
        pytest.skip(f"no wire binary at {path}")
    return path
