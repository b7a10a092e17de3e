"""Bad arguments raise Python exceptions carrying the CLI's messages."""

import subprocess

import numpy as np
import pytest

import dropd
from conftest import SIMULATED_CONFIG, dropd_binary


def test_wrong_image_shape_is_a_value_error(system, synthetic):
    _, depth, stamp = synthetic.frame(0)
    with pytest.raises(ValueError, match=r"image: is 10x10 but the camera is 320x240"):
        system.track(np.zeros((10, 10, 3), np.uint8), stamp, depth=depth)
    with pytest.raises(ValueError,
                       match=r"rgb: expected a uint8 array .* got shape \(240, 320, 4\)"):
        system.track(np.zeros((240, 320, 4), np.uint8), stamp, depth=depth)
    with pytest.raises(ValueError, match=r"rgb: expected a uint8 array .*dtype float64"):
        system.track(np.zeros((240, 320, 3)), stamp, depth=depth)
    rgb, _, _ = synthetic.frame(0)
    with pytest.raises(ValueError, match=r"depth: is 32x24 but the image is 320x240"):
        system.track(rgb, stamp, depth=np.ones((24, 32), np.float32))


def test_timestamps_must_increase(system, synthetic):
    rgb, depth, stamp = synthetic.frame(0)
    system.track(rgb, stamp, depth=depth)
    with pytest.raises(ValueError, match="timestamp: must increase"):
        system.track(rgb, stamp, depth=depth)


def test_depth_kind_must_match_the_config(system, synthetic):
    rgb, _, stamp = synthetic.frame(0)
    with pytest.raises(ValueError,
                       match="'depth.model': 'simulated:dav2' reads a depth image: call TrackRGBD"):
        system.track(rgb, stamp)


def cli_error(*args):
    """The error line `dropd run` prints for these arguments (exit code 2 = bad input)."""
    result = subprocess.run([dropd_binary(), "run", *args], capture_output=True, text=True)
    assert result.returncode == 2, result.stderr
    return result.stderr.strip().splitlines()[-1].split("[error] ", 1)[1]


def test_missing_config_matches_the_cli(synthetic, tmp_path):
    missing = str(tmp_path / "missing.yaml")
    expected = cli_error("--config", missing, "--dataset", str(synthetic.folder),
                         "--out", str(tmp_path / "out"))
    with pytest.raises(FileNotFoundError) as error:
        dropd.System(missing, synthetic.calibration)
    assert str(error.value) == expected


def test_unknown_config_key_matches_the_cli(synthetic, tmp_path):
    config = tmp_path / "typo.yaml"
    config.write_text("depth:\n  modle: fastdepth\n")
    expected = cli_error("--config", str(config), "--dataset", str(synthetic.folder),
                         "--out", str(tmp_path / "out"))
    with pytest.raises(ValueError) as error:
        dropd.System(str(config), synthetic.calibration)
    assert str(error.value) == expected and "depth.modle" in expected


def test_bad_camera_arguments(synthetic):
    with pytest.raises(ValueError, match="unknown camera preset|tum_fr9"):
        dropd.System(SIMULATED_CONFIG, "tum_fr9")
    with pytest.raises(ValueError, match="camera.fx"):
        dropd.System(SIMULATED_CONFIG,
                     {"width": 320, "height": 240, "fy": 200, "cx": 160, "cy": 120})
    with pytest.raises(ValueError, match="no camera"):
        dropd.System(SIMULATED_CONFIG)
    with pytest.raises(FileNotFoundError, match="file not found"):
        dropd.System(SIMULATED_CONFIG, "/nonexistent/camera.yaml")
