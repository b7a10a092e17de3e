#!/usr/bin/python3
"""Writes the seed corpora of the fuzz targets into fuzz/corpus/<target>/ (docs/fuzzing.md).

Every seed is made here from scratch: small valid files in each format, plus a few broken ones.
A name starting with ok_ must be accepted and bad_ rejected (the replay test checks that). Run
with Debian's Python (it needs python3-torch and python3-onnx): /usr/bin/python3 fuzz/make_seeds.py
"""

import io
import os
import struct
import sys
import zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def write(target, name, data):
    folder = os.path.join(ROOT, target)
    os.makedirs(folder, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


def text_seeds():
    write("tum_trajectory", "ok_comments_tabs_commas.txt",
          "# ground truth\n\n1.0 1 2 3 0 0 0 1\n2.0\t4\t5\t6\t0\t0\t0\t2\n3.0,7,8,9,0,0,1,0\r\n")
    # Like TUM's fr2/desk ground truth: one stamp twice, the later pose wins.
    write("tum_trajectory", "ok_duplicate_stamp.txt",
          "# timestamp tx ty tz qx qy qz qw\n1311868164.3639 -0.0062 -0.0033 0.0106 0.0018 "
          "-0.0051 0.0020 1.0000\n1311868164.3739 -0.0064 -0.0034 0.0101 0.0016 -0.0049 0.0021 "
          "1.0000\n\n# repeated\n1311868164.3739 -0.0063 -0.0035 0.0100 0.0016 -0.0049 0.0021 "
          "1.0000\n1311868164.3839 -0.0065 -0.0036 0.0099 0.0017 -0.0048 0.0022 1.0000\n")
    write("tum_trajectory", "bad_field_count.txt", "1.0 1 2 3 0 0 1\n")
    write("tum_trajectory", "bad_decreasing.txt", "2.0 1 2 3 0 0 0 1\n1.0 1 2 3 0 0 0 1\n")
    write("tum_trajectory", "bad_zero_quaternion.txt", "1.0 1 2 3 0 0 0 0\n")

    identity = "1 0 0 0 0 1 0 0 0 0 1 0\n"
    moved = "0 -1 0 0.5 1 0 0 0.25 0 0 1 -1\n"
    write("kitti_trajectory", "ok_poses.txt", identity + moved)
    write("kitti_trajectory", "ok_poses_and_times.txt", identity + moved + "\0" + "0.0\n0.1\n")
    write("kitti_trajectory", "bad_not_rotation.txt", "2 0 0 0 0 1 0 0 0 0 1 0\n")
    write("kitti_trajectory", "bad_times_count.txt", identity + "\0" + "0.0\n0.1\n")

    write("timestamped_list", "ok_rgb.txt",
          "# color images\n# timestamp filename\n1305031102.175304 rgb/1305031102.175304.png\n"
          "1305031102.211214 rgb/1305031102.211214.png\n")
    write("timestamped_list", "bad_duplicate.txt", "1.0 rgb/a.png\n1.0 rgb/b.png\n")
    write("timestamped_list", "bad_fields.txt", "1.0\n")
    # Accepted by design: lists may point outside their folder (images are only ever read).
    write("timestamped_list", "parent_folder_path.txt", "1.0 ../images/0001.png\n")


def yaml_seeds():
    explicit = ("camera:\n  width: 640\n  height: 480\n  fx: 525.0\n  fy: 525.0\n  cx: 319.5\n"
                "  cy: 239.5\n  k1: 0.1\n  k2: -0.2\ndepth_factor: 5000\nfps: 30\n")
    write("calibration_yaml", "ok_explicit.yaml", explicit)
    write("calibration_yaml", "ok_preset.yaml", "camera: {preset: tum_fr2}\n")
    write("calibration_yaml", "bad_cx_outside.yaml", explicit.replace("cx: 319.5", "cx: 99999"))
    write("calibration_yaml", "bad_k1_huge.yaml", explicit.replace("k1: 0.1", "k1: 1e6"))
    write("calibration_yaml", "bad_unknown_key.yaml", explicit + "fsp: 30\n")

    old = ("%YAML:1.0\nCamera.type: \"PinHole\"\nCamera.fx: 517.3\nCamera.fy: 516.5\n"
           "Camera.cx: 318.6\nCamera.cy: 255.3\nCamera.k1: 0.26\nCamera.k2: -0.95\n"
           "Camera.p1: -0.005\nCamera.p2: 0.003\nCamera.k3: 1.16\nCamera.fps: 30.0\n"
           "DepthMapFactor: 5000.0\nORBextractor.nFeatures: 1000\n")
    write("orbslam_settings", "ok_old_style.yaml", old)
    write("orbslam_settings", "ok_camera1_style.yaml",
          "%YAML:1.0\nFile.version: \"1.0\"\nCamera.type: \"PinHole\"\nCamera1.fx: 535.4\n"
          "Camera1.fy: 539.2\nCamera1.cx: 320.1\nCamera1.cy: 247.6\nCamera.width: 640\n"
          "Camera.height: 480\nCamera.fps: 15\nRGBD.DepthMapFactor: 1000.0\n"
          "IMU.T_b_c1: !!opencv-matrix\n   rows: 2\n   cols: 2\n   dt: f\n"
          "   data: [1.0, 0.0, 0.0, 1.0]\n")
    write("orbslam_settings", "bad_fisheye.yaml",
          old.replace("\"PinHole\"", "\"KannalaBrandt8\""))
    write("orbslam_settings", "bad_k1_huge.yaml", old.replace("Camera.k1: 0.26", "Camera.k1: 1e6"))

    write("run_config", "ok_sensor_orb.yaml",
          "camera:\n  preset: tum_fr1\ndataset:\n  require_depth: false\ndepth:\n  model: sensor\n"
          "keypoints:\n  detector: orb\n  budget: 1000\nsegmentation:\n  model: none\n")
    write("run_config", "ok_paper_pipeline.yaml",
          "camera: {preset: tum_fr1}\ndataset: {max_difference: 0.02, offset: -0.02}\n"
          "depth: {model: fastdepth, d_max: 10.0}\nkeypoints: {detector: keynet, budget: 1000}\n"
          "segmentation: {model: yolo}\nmasking: {dynamic_classes: [person], "
          "dilation_radius_px: 15}\nslam:\n  depth_scale:\n    mode: map_consistent\n")
    # Found by the fuzzer: a class name that is not UTF-8 passed the loader, then made the
    # metrics.json writer throw; YamlReader now rejects it.
    write("run_config", "bad_non_utf8_class_name.yaml",
          b"camera: {preset: tum_fr1}\nmasking: {dynamic_classes: [p\x93\x8d\x8c\x90n]}\n")
    write("run_config", "bad_unknown_key.yaml", "depth:\n  modle: sensor\n")
    write("run_config", "bad_type.yaml", "keypoints:\n  budget: many\n")


def png_chunk(kind, payload):
    body = kind + payload
    return struct.pack(">I", len(payload)) + body + struct.pack(">I", zlib.crc32(body))


def png(width, height, bit_depth, rows):
    """A greyscale PNG; `rows` are lists of samples."""
    raw = b""
    for row in rows:
        raw += b"\0" + b"".join(
            struct.pack(">H" if bit_depth == 16 else "B", v) for v in row)
    header = struct.pack(">IIBBBBB", width, height, bit_depth, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", header) +
            png_chunk(b"IDAT", zlib.compress(raw)) + png_chunk(b"IEND", b""))


def image_seeds():
    depth = png(3, 2, 16, [[0, 5000, 65535], [1, 25000, 0]])
    write("depth_png", "ok_16bit.png", depth)
    write("depth_png", "bad_8bit.png", png(2, 2, 8, [[0, 1], [2, 3]]))
    write("depth_png", "bad_truncated.png", depth[:40])


def crc_container(magic, version, payload):
    header = magic + struct.pack("<IQ", version, len(payload))
    return header + payload + struct.pack("<I", zlib.crc32(header + payload))


def map_payload(fx=525.0):
    p = struct.pack("<ii", 640, 480) + struct.pack("<9d", fx, 525.0, 319.5, 239.5, 0, 0, 0, 0, 0)
    source = b"sensor"
    p += struct.pack("<B", 1) + struct.pack("<I", len(source)) + source
    p += struct.pack("<dIdi", 1.2, 8, 16.0, 15)
    # One keyframe (id 0, identity pose, origin of component 0) with two keypoints, the first of
    # which observes map point 7.
    p += struct.pack("<Q", 1)
    p += struct.pack("<QQd", 0, 0, 1305031102.0) + struct.pack("<4d", 1, 0, 0, 0)
    p += struct.pack("<3d", 0, 0, 0) + struct.pack("<Bi", 1, 0) + struct.pack("<Q", 2**64 - 1)
    p += struct.pack("<Q", 2)
    for i, point in enumerate([7, 2**64 - 1]):
        p += struct.pack("<4d", 100.0 + i, 200.0, 100.0 + i, 200.0) + struct.pack("<if", 0, 0.5)
        p += bytes(range(i, i + 32)) + struct.pack("<d", 1.5) + b"\x10\x20\x30"
        p += struct.pack("<dQ", 1.5, point)
    p += struct.pack("<Q", 0)  # loop edges
    # One map point, seen by keyframe 0's keypoint 0.
    p += struct.pack("<Q", 1) + struct.pack("<Q", 7) + struct.pack("<3d", -0.3, -0.1, 1.5)
    p += bytes(range(32)) + b"\x10\x20\x30" + struct.pack("<Q", 0)
    p += struct.pack("<Q", 1) + struct.pack("<QI", 0, 0)
    return p


def binary_seeds():
    payload = map_payload()
    write("map_file", "ok_wrapped_one_keyframe.bin", b"\0" + payload)
    write("map_file", "ok_raw_container.bin", b"\1" + crc_container(b"DROPDMAP", 1, payload))
    write("map_file", "bad_wrapped_other_camera.bin", b"\0" + map_payload(fx=600.0))
    write("map_file", "bad_wrapped_trailing_byte.bin", b"\0" + payload + b"\0")
    corrupt = bytearray(crc_container(b"DROPDMAP", 1, payload))
    corrupt[30] ^= 0xFF
    write("map_file", "bad_raw_checksum.bin", b"\1" + bytes(corrupt))

    # Vocabulary: k = 2, L = 2; the root and its first child are inner nodes, three leaves.
    no_word = 2**32 - 1
    nodes = [(1, 2, no_word), (3, 2, no_word), (0, 0, 0), (0, 0, 1), (0, 0, 2)]
    voc = struct.pack("<IIQQQ", 2, 2, 10, len(nodes), 3)
    for i, (first, count, word) in enumerate(nodes):
        voc += bytes([(i * 37 + b) % 256 for b in range(32)]) + struct.pack("<IHI", first, count,
                                                                             word)
    voc += struct.pack("<3d", 0.5, 1.0, 2.0)
    write("vocabulary", "ok_wrapped_tree.bin", b"\0" + voc)
    write("vocabulary", "ok_raw_container.bin", b"\1" + crc_container(b"DROPDVOC", 1, voc))
    write("vocabulary", "bad_wrapped_words.bin", b"\0" + voc[:-8])
    write("vocabulary", "bad_raw_magic.bin", b"\1" + crc_container(b"DROPDMAP", 1, voc))


def model_seeds():
    import torch  # Debian's python3-torch
    import onnx
    from onnx import TensorProto, helper

    torch.manual_seed(0)
    state = {"conv.weight": torch.randn(2, 1, 3, 3), "conv.bias": torch.zeros(2, dtype=torch.float64),
             "bn.num_batches_tracked": torch.tensor(3)}
    for name, obj in [("ok_state_dict.pth", state),
                      ("ok_checkpoint.pth", {"state_dict": state, "epoch": 4})]:
        buffer = io.BytesIO()
        torch.save(obj, buffer, _use_new_zipfile_serialization=False)
        write("torch_pickle", name, buffer.getvalue())
        if name == "ok_state_dict.pth":
            write("torch_pickle", "bad_truncated.pth", buffer.getvalue()[:-9])

    graph = helper.make_graph(
        [helper.make_node("Identity", ["image"], ["depth"])], "tiny",
        [helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 3, 4, 4])],
        [helper.make_tensor_value_info("depth", TensorProto.FLOAT, [1, 3, "h", 4])])
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 13)])
    data = model.SerializeToString()
    write("onnx_model_info", "ok_identity.onnx", data)
    write("onnx_model_info", "bad_truncated.onnx", data[:len(data) // 2])
    write("onnx_model_info", "bad_not_protobuf.onnx", b"\xff\xff\xff\xff not a model")


if __name__ == "__main__":
    text_seeds()
    yaml_seeds()
    image_seeds()
    binary_seeds()
    model_seeds()
    print("seeds written to", ROOT, file=sys.stderr)
