"""dropd.System: tracking synthetic frames, trajectory, map points, maps, and the GIL."""

import threading

import numpy as np
import pytest

import dropd
from conftest import SIMULATED_CONFIG, displacement


def track_frames(system, synthetic, count, start=0):
    poses, states = [], []
    for i in range(start, start + count):
        rgb, depth, stamp = synthetic.frame(i)
        pose, state = system.track(rgb, stamp, depth=depth)
        states.append(state)
        if pose is not None:
            poses.append(pose)
    return poses, states


def test_tracking_follows_the_ground_truth_motion(system, synthetic):
    poses, states = track_frames(system, synthetic, 30)
    assert states[-1] == "ok" and system.state == "ok"
    assert states.count("ok") >= 28, states
    assert all(p.shape == (4, 4) and p.dtype == np.float64 for p in poses)
    gt = dropd.read_trajectory(synthetic.groundtruth)
    gt_moved = float(np.linalg.norm(gt[29, 1:4] - gt[0, 1:4]))
    assert gt_moved > 0.02
    assert displacement(poses) == pytest.approx(gt_moved, rel=0.25)


def test_trajectory_and_map_points(system, synthetic):
    track_frames(system, synthetic, 20)
    trajectory = system.trajectory()
    assert trajectory.shape[1] == 8 and trajectory.shape[0] >= 18
    assert np.all(np.diff(trajectory[:, 0]) > 0)
    np.testing.assert_allclose(np.linalg.norm(trajectory[:, 4:8], axis=1), 1.0, atol=1e-9)
    points = system.map_points()
    assert points.ndim == 2 and points.shape[1] == 6 and points.shape[0] > 100
    assert np.all((points[:, 3:] >= 0) & (points[:, 3:] <= 255))
    assert points[:, 3:].max() > 0  # colours were kept
    # The estimated trajectory matches the ground truth: ATE of a good run is centimetre level.
    ate = dropd.ate(synthetic.groundtruth, trajectory, align="se3")
    assert ate["pairs"] == trajectory.shape[0] and ate["rmse"] < 0.03


def test_save_and_load_map(system, synthetic, tmp_path):
    track_frames(system, synthetic, 20)
    map_file = tmp_path / "room.dmap"
    system.save_map(str(map_file))
    assert map_file.stat().st_size > 1000
    keyframes = system.keyframe_trajectory().shape[0]
    system.load_map(str(map_file))
    assert system.keyframe_trajectory().shape[0] == keyframes
    # Tracking goes on against the loaded map (relocalisation, then tracking).
    _, states = track_frames(system, synthetic, 10, start=20)
    assert "ok" in states, states
    with pytest.raises(FileNotFoundError, match="does not exist|not found"):
        system.load_map(str(tmp_path / "missing.dmap"))


def test_shutdown_stops_tracking(system, synthetic):
    track_frames(system, synthetic, 3)
    system.shutdown()
    rgb, depth, stamp = synthetic.frame(3)
    with pytest.raises(RuntimeError, match="after Shutdown"):
        system.track(rgb, stamp, depth=depth)
    assert system.trajectory().shape[0] >= 2  # results stay readable


def test_tracking_releases_the_gil(synthetic):
    frames = [synthetic.frame(i) for i in range(8)]
    system = dropd.System(SIMULATED_CONFIG, synthetic.calibration, sequential=True)
    done = threading.Event()

    def worker():
        for rgb, depth, stamp in frames:
            system.track(rgb, stamp, depth=depth)
        done.set()

    thread = threading.Thread(target=worker)
    spins = 0
    thread.start()
    while not done.is_set():
        spins += 1  # runs only while the worker does not hold the GIL
    thread.join()
    system.shutdown()
    # Holding the GIL through each track call would leave a handful of spins between calls.
    assert spins > 10000, spins


def test_monocular_tracking_with_fastdepth_on_tum(tmp_path):
    from conftest import Sequence, require_resource

    require_resource("DROPD_MODELS", "fastdepth/fastdepth.onnx")
    clip = Sequence(require_resource("DROPD_DATA", "rgbd_dataset_freiburg1_xyz"))
    config = tmp_path / "fastdepth_orb.yaml"
    config.write_text("depth:\n  model: fastdepth\n  scaling: raw\nkeypoints:\n  detector: orb\n"
                      "segmentation:\n  model: none\n")
    with dropd.System(str(config), "tum_fr1", sequential=True) as system:
        assert not system.needs_depth and system.depth_name == "fastdepth"
        poses, states = [], []
        for stamp, path in clip.rgb[:15]:
            pose, state = system.track(dropd.load_image(path), stamp)
            states.append(state)
            if pose is not None:
                poses.append(pose)
        assert states.count("ok") + states.count("weak") >= 12, states
        assert displacement(poses) > 0.005  # fr1/xyz moves ~1 cm in half a second
