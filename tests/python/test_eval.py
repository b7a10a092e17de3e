"""dropd.ate: the evaluator of `dropd eval`."""

import numpy as np
import pytest

import dropd


def trajectory(n=50):
    t = np.linspace(0.0, 5.0, n)
    rows = np.zeros((n, 8))
    rows[:, 0] = 100.0 + t
    rows[:, 1] = np.cos(t)
    rows[:, 2] = np.sin(t)
    rows[:, 3] = 0.1 * t
    rows[:, 7] = 1.0  # identity rotation (qw)
    return rows


def test_identical_trajectories_have_zero_error():
    gt = trajectory()
    for align in ("none", "se3", "sim3"):
        result = dropd.ate(gt, gt.copy(), align=align)
        assert result["rmse"] == pytest.approx(0.0, abs=1e-9)
        assert result["pairs"] == len(gt) and result["align"] == align


def test_shifted_trajectory_has_the_shift_as_error():
    gt = trajectory()
    est = gt.copy()
    est[:, 1] += 0.1
    assert dropd.ate(gt, est, align="none")["rmse"] == pytest.approx(0.1, abs=1e-9)
    # A rigid shift is what SE3 alignment removes; a scaled copy needs Sim3.
    assert dropd.ate(gt, est, align="se3")["rmse"] == pytest.approx(0.0, abs=1e-9)
    scaled = gt.copy()
    scaled[:, 1:4] *= 2.0
    assert dropd.ate(gt, scaled, align="se3")["rmse"] > 0.1
    result = dropd.ate(gt, scaled, align="sim3")
    assert result["rmse"] == pytest.approx(0.0, abs=1e-9)
    assert result["scale"] == pytest.approx(0.5)


def test_files_and_arrays_agree(tmp_path):
    gt = trajectory()
    path = tmp_path / "gt.txt"
    np.savetxt(path, gt, header="timestamp tx ty tz qx qy qz qw")
    np.testing.assert_allclose(dropd.read_trajectory(str(path)), gt, atol=1e-12)
    noisy = gt.copy()
    noisy[::2, 2] += 0.01
    assert dropd.ate(str(path), noisy)["rmse"] == pytest.approx(dropd.ate(gt, noisy)["rmse"])


def test_bad_arguments():
    gt = trajectory()
    with pytest.raises(ValueError, match="invalid configuration 'align'"):
        dropd.ate(gt, gt, align="affine")
    with pytest.raises(ValueError, match=r"est: expected .*\(N, 8\) array.* got shape \(50, 7\)"):
        dropd.ate(gt, gt[:, :7])
    later = gt.copy()
    later[:, 0] += 1000.0
    with pytest.raises(ValueError, match="timestamp"):
        dropd.ate(gt, later)
    with pytest.raises(FileNotFoundError, match="file not found"):
        dropd.ate("/nonexistent/gt.txt", gt)
