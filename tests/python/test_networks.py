"""The perception networks on their own: dropd.DepthEstimator and dropd.Segmenter."""

import numpy as np
import pytest

import dropd
from conftest import Sequence, require_resource


@pytest.fixture(scope="module")
def tum_frame():
    clip = Sequence(require_resource("DROPD_DATA", "rgbd_dataset_freiburg1_xyz"))
    return dropd.load_image(clip.rgb[0][1]), dropd.load_depth(clip.depth[0][1])


def test_fastdepth_predicts_metric_depth(tum_frame):
    require_resource("DROPD_MODELS", "fastdepth/fastdepth.onnx")
    rgb, sensor = tum_frame
    estimator = dropd.DepthEstimator("fastdepth")
    depth = estimator.predict(rgb)
    assert depth.shape == rgb.shape[:2] and depth.dtype == np.float32
    valid = (depth > 0) & (sensor > 0)
    assert valid.mean() > 0.5
    # Metric, not relative or inverse: NYU-trained FastDepth sees fr1/xyz ~1.9x too far (global
    # scale calibrated on the clip: 0.534, docs/benchmarks.md), so the median ratio lies in
    # [1.2, 2.5]; a channel-order or unit mistake moves it out.
    ratio = np.median(depth[valid]) / np.median(sensor[valid])
    assert 1.2 < ratio < 2.5, ratio


def test_yolo_segments_into_consistent_arrays(tum_frame):
    require_resource("DROPD_MODELS", "yolov8n-seg/yolov8n-seg.onnx")
    rgb, _ = tum_frame
    segmenter = dropd.Segmenter("yolo", score_threshold=0.05)
    out = segmenter.segment(rgb)
    n = len(out["class_ids"])
    assert out["masks"].shape == (n, *rgb.shape[:2]) and out["masks"].dtype == np.bool_
    assert out["scores"].shape == (n,) and out["boxes"].shape == (n, 4)
    assert n > 0  # the desk clutter of fr1/xyz gives detections at a low threshold
    assert np.all((out["scores"] >= 0.05) & (out["scores"] <= 1.0))
    assert all(out["masks"][i].any() for i in range(n))


def test_network_arguments_are_checked():
    with pytest.raises(ValueError, match="'depth.model'"):
        dropd.DepthEstimator("sensor")
    with pytest.raises(ValueError, match="neither a known model name"):
        dropd.Segmenter("mystery")
    with pytest.raises(FileNotFoundError, match="not found"):
        dropd.DepthEstimator("/nonexistent/depth.onnx")
