#!/usr/bin/python3
"""Writes a copy of a YOLOv8/11-seg ONNX model for another (fixed) input size, or in the standard
Ultralytics layout.

DropD's yolov8n-seg.onnx (converted from TFLite) has its input size baked into constants: the
anchor grid and stride tables of the box decoder, the box normaliser (1/640) and the Reshape shapes
of the head (6400/1600/400 cells at strides 8/16/32, 8400 anchors). OpenCV DNN therefore cannot run
it at another size. This script regenerates exactly those constants for W x H (multiples of 32), so
e.g. a 320x320 copy runs about 4x faster. The weights are untouched.

With --layout ultralytics it also wraps the graph into the layout of a standard Ultralytics export:
input "images" [1,3,H,W], "output0" [1,116,N] with boxes in network pixels, "output1"
[1,32,H/4,W/4] (used by the tests to exercise that decoding path).

--metadata KEY=VALUE (repeatable) sets ONNX metadata_props as an Ultralytics export writes them
("description", "task", ...). With --layout ultralytics it gives the tests a stand-in for a YOLO11-seg
export: YOLO11-seg has exactly the YOLOv8-seg head layout (output0 [1,116,N], output1 [1,32,H/4,W/4]),
so only the metadata names the generation; the weights stay YOLOv8n's.

Run with Debian's Python (python3-onnx, numpy):
  /usr/bin/python3 scripts/resize_yolo_onnx.py --input $DROPD_MODELS/yolov8n-seg/yolov8n-seg.onnx \
      --size 320                 # -> ~/.cache/dropd/models/yolov8n-seg-320x320.onnx
The output never goes into the repository sources or next to the source model (models there are
read-only shared resources); --output may name any other file, including one in a build tree.
"""

import argparse
import os
import sys
from pathlib import Path

import numpy as np
import onnx
from onnx import helper, numpy_helper

STRIDES = (8, 16, 32)


def anchor_grid(width, height):
    """(2, N) cell centres in grid units, strides 8/16/32 in order, x fastest (Ultralytics order)."""
    cols = []
    for s in STRIDES:
        ys, xs = np.meshgrid(np.arange(height // s), np.arange(width // s), indexing="ij")
        cols.append(np.stack([xs.ravel() + 0.5, ys.ravel() + 0.5]))
    return np.concatenate(cols, axis=1).astype(np.float32)


def stride_table(width, height):
    return np.concatenate(
        [np.full((width // s) * (height // s), s, np.float32) for s in STRIDES])


def cells(width, height):
    return {s: (width // s) * (height // s) for s in STRIDES}


def input_size(model):
    dims = [d.dim_value for d in model.graph.input[0].type.tensor_type.shape.dim]
    if len(dims) != 4 or dims[3] != 3:
        sys.exit(f"expected an NHWC input [1,H,W,3], got {dims}")
    return dims[2], dims[1]  # width, height


def classify_and_replace(array, old_wh, new_wh):
    """New value for a float constant whose last axis is the anchor axis, or exit if unknown."""
    old_w, old_h = old_wh
    new_w, new_h = new_wh
    if array.shape[:2] == (1, 2) and np.allclose(array[0], anchor_grid(old_w, old_h)):
        return anchor_grid(new_w, new_h)[None]
    if array.shape[:2] == (1, 4) and np.allclose(array[0], stride_table(old_w, old_h)[None]):
        return np.repeat(stride_table(new_w, new_h)[None, None], 4, axis=1)
    if array.shape[:2] == (1, 4) and np.allclose(array, array.flat[0]):
        if not np.isclose(array.flat[0], 1.0 / old_w) or old_w != old_h:
            sys.exit(f"unexpected box normaliser value {array.flat[0]}")
        n = sum(cells(new_w, new_h).values())
        rows = np.array([1.0 / new_w, 1.0 / new_h, 1.0 / new_w, 1.0 / new_h], np.float32)
        return np.repeat(rows[:, None], n, axis=1)[None]
    sys.exit(f"unrecognised anchor-sized constant of shape {array.shape}")


def resize(model, new_w, new_h):
    old_w, old_h = input_size(model)
    old_cells, new_cells = cells(old_w, old_h), cells(new_w, new_h)
    old_n, new_n = sum(old_cells.values()), sum(new_cells.values())
    count_map = {old_cells[s]: new_cells[s] for s in STRIDES}
    count_map[old_n] = new_n
    reshape_shapes = {n.input[1] for n in model.graph.node if n.op_type == "Reshape"}
    changed = 0
    for init in model.graph.initializer:
        array = numpy_helper.to_array(init)
        if init.name in reshape_shapes:
            new = np.array([count_map.get(int(v), int(v)) for v in array], dtype=array.dtype)
        elif array.dtype == np.float32 and array.ndim == 3 and array.shape[-1] == old_n:
            new = classify_and_replace(array, (old_w, old_h), (new_w, new_h))
        else:
            continue
        if new.shape != array.shape or not np.array_equal(new, array):
            init.CopyFrom(numpy_helper.from_array(new.astype(array.dtype), init.name))
            changed += 1
    dims = model.graph.input[0].type.tensor_type.shape.dim
    dims[1].dim_value, dims[2].dim_value = new_h, new_w
    for out in model.graph.output:
        d = out.type.tensor_type.shape.dim
        if len(d) == 3:
            d[2].dim_value = new_n
        elif len(d) == 4:
            d[1].dim_value, d[2].dim_value = new_h // 4, new_w // 4
    del model.graph.value_info[:]
    print(f"{old_w}x{old_h} ({old_n} anchors) -> {new_w}x{new_h} ({new_n} anchors), "
          f"{changed} constants rewritten")


def to_ultralytics_layout(model):
    """Wraps the NHWC/normalised graph into the NCHW/pixel layout of an Ultralytics export."""
    graph = model.graph
    width, height = input_size(model)
    old_in = graph.input[0].name
    pred, protos = graph.output[0], graph.output[1]
    channels = pred.type.tensor_type.shape.dim[1].dim_value
    anchors = pred.type.tensor_type.shape.dim[2].dim_value
    nm = protos.type.tensor_type.shape.dim[3].dim_value
    scale = np.ones((1, channels, 1), np.float32)
    scale[0, :4, 0] = [width, height, width, height]
    graph.initializer.append(numpy_helper.from_array(scale, "dropd_box_scale"))
    graph.node.insert(0, helper.make_node("Transpose", ["images"], [old_in], perm=[0, 2, 3, 1]))
    graph.node.append(helper.make_node("Mul", [pred.name, "dropd_box_scale"], ["output0"]))
    graph.node.append(helper.make_node("Transpose", [protos.name], ["output1"], perm=[0, 3, 1, 2]))
    del graph.input[:]
    graph.input.append(helper.make_tensor_value_info("images", onnx.TensorProto.FLOAT,
                                                     [1, 3, height, width]))
    del graph.output[:]
    graph.output.append(helper.make_tensor_value_info("output0", onnx.TensorProto.FLOAT,
                                                      [1, channels, anchors]))
    graph.output.append(helper.make_tensor_value_info("output1", onnx.TensorProto.FLOAT,
                                                      [1, nm, height // 4, width // 4]))
    print("wrapped into the Ultralytics layout: images[1,3,H,W] -> output0 (pixels), output1 NCHW")


def in_build_tree(path, repo):
    """True if a folder between `path` and the repository root is a CMake build tree."""
    for parent in path.parents:
        if parent == repo:
            return False
        if (parent / "CMakeCache.txt").exists():
            return True
    return False


def check_destination(output, source):
    repo = Path(__file__).resolve().parent.parent
    out = output.resolve()
    source_dir = source.resolve().parent
    if out == source_dir or source_dir in out.parents:
        sys.exit(f"refusing to write {out}: it is next to the source model (use a cache folder)")
    if repo in out.parents and not in_build_tree(out, repo):
        sys.exit(f"refusing to write {out}: it is inside the repository {repo} "
                 "(use a cache folder or a build tree)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--input", required=True, type=Path)
    parser.add_argument("--size", type=int, help="square input size (multiple of 32)")
    parser.add_argument("--width", type=int)
    parser.add_argument("--height", type=int)
    parser.add_argument("--layout", choices=["keep", "ultralytics"], default="keep")
    parser.add_argument("--output", type=Path, help="default: ~/.cache/dropd/models/<name>.onnx")
    parser.add_argument("--metadata", action="append", default=[], metavar="KEY=VALUE",
                        help="ONNX metadata_props entry, e.g. task=segment (repeatable)")
    args = parser.parse_args()
    metadata = {}
    for entry in args.metadata:
        key, sep, value = entry.partition("=")
        if not sep or not key:
            sys.exit(f"--metadata expects KEY=VALUE, got {entry!r}")
        metadata[key] = value

    model = onnx.load(str(args.input))
    old_w, old_h = input_size(model)
    width = args.width or args.size or old_w
    height = args.height or args.size or old_h
    if width % 32 or height % 32:
        sys.exit(f"width and height must be multiples of 32, got {width}x{height}")
    if args.output is None:
        cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "dropd" / "models"
        suffix = "-ultralytics" if args.layout == "ultralytics" else ""
        args.output = cache / f"{args.input.stem}-{width}x{height}{suffix}.onnx"
    check_destination(args.output, args.input)

    if (width, height) != (old_w, old_h):
        resize(model, width, height)
    if args.layout == "ultralytics":
        to_ultralytics_layout(model)
    if metadata:
        onnx.helper.set_model_props(model, metadata)
    onnx.checker.check_model(model)
    inferred = onnx.shape_inference.infer_shapes(model, strict_mode=True)
    shapes = [[d.dim_value for d in o.type.tensor_type.shape.dim] for o in inferred.graph.output]
    args.output.parent.mkdir(parents=True, exist_ok=True)
    onnx.save(model, str(args.output))
    print(f"wrote {args.output} (outputs {shapes})")


if __name__ == "__main__":
    main()
