"""Fixtures of the dropd Python tests (run by ctest: tests/python/CMakeLists.txt).

Models and the TUM clip are never committed: tests that need them skip with a message outside CI
and fail with CI=true, like the C++ tests (tests/common/test_env.h).
"""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import dropd

HERE = pathlib.Path(__file__).resolve().parent
SIMULATED_CONFIG = str(HERE / "simulated_orb.yaml")


def require_resource(variable, relative):
    """The path of a model / data file under $variable, or skip (fail in CI) without it."""
    root = os.environ.get(variable, "")
    path = pathlib.Path(root) / relative if root else None
    if path is None or not path.exists():
        message = f"{relative} not found: set {variable} to the folder that holds it"
        if os.environ.get("CI", "") in ("true", "1"):
            pytest.fail(message)
        pytest.skip(message)
    return path


def dropd_binary():
    binary = os.environ.get("DROPD_BIN", "")
    if not binary or not os.path.exists(binary):
        pytest.fail("DROPD_BIN must name the built dropd program (ctest sets it)")
    return binary


class Sequence:
    """A TUM-layout sequence read with dropd's own readers (no OpenCV or PIL needed)."""

    def __init__(self, folder):
        self.folder = pathlib.Path(folder)
        self.rgb = self._list("rgb.txt")
        self.depth = self._list("depth.txt")
        self.calibration = str(self.folder / "calibration.yaml")
        self.groundtruth = str(self.folder / "groundtruth.txt")

    def _list(self, name):
        path = self.folder / name
        if not path.exists():
            return []
        rows = []
        for line in path.read_text().splitlines():
            if line and not line.startswith("#"):
                stamp, file_name = line.split()[:2]
                rows.append((float(stamp), str(self.folder / file_name)))
        return rows

    def frame(self, i):
        """(rgb uint8 HxWx3, depth float32 HxW metres, timestamp) of frame i."""
        stamp, rgb_path = self.rgb[i]
        return dropd.load_image(rgb_path), dropd.load_depth(self.depth[i][1]), stamp


@pytest.fixture(scope="session")
def synthetic(tmp_path_factory):
    """40 frames of `dropd sim --scenario static_room` at 320x240."""
    out = tmp_path_factory.mktemp("sim") / "static_room"
    subprocess.run([dropd_binary(), "sim", "--scenario", "static_room", "--frames", "40",
                    "--size", "320x240", "--out", str(out)], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return Sequence(out)


@pytest.fixture()
def system(synthetic):
    """A deterministic System on the synthetic sequence's camera, simulated network depth."""
    with dropd.System(SIMULATED_CONFIG, synthetic.calibration, sequential=True) as s:
        yield s


def displacement(poses):
    """Distance between the first and last camera centre of 4x4 poses."""
    return float(np.linalg.norm(poses[-1][:3, 3] - poses[0][:3, 3]))
