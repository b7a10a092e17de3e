#!/usr/bin/python3
"""Makes a long TUM-layout sequence out of a short one by replaying it N times back to back, for
memory-growth measurements (docs/benchmarks.md "Memory vs input length").

Rendering 20,000 frames with `dropd sim` takes hours on two cores; one lap of `loop_room` (900
frames = its 30 s period at 30 Hz) replayed 22 times is the same camera path driven round the room
22 times. The output folder holds symbolic links to the input's image folders and files, and
rgb.txt / depth.txt / mask.txt / groundtruth.txt with every timestamp shifted by k x the period
(the input's time span plus one frame interval), so timestamps stay strictly increasing. Where the
last frame does not join the first smoothly (loop_room's small wobble), the ground truth has the
same jump, so ATE stays meaningful.

    dropd sim --scenario loop_room --size 320x240 --frames 900 --out loop900
    scripts/repeat_sequence.py --input loop900 --frames 20000 --output loop20k

Standard library only.
"""

import argparse
import os
import sys

LISTS = ("rgb.txt", "depth.txt", "mask.txt", "groundtruth.txt")


def read_list(path):
    """(timestamp, rest of line) pairs of a TUM list; comments and blank lines dropped."""
    entries = []
    with open(path) as f:
        for line in f:
            if not line.strip() or line.startswith("#"):
                continue
            stamp, _, rest = line.strip().partition(" ")
            entries.append((float(stamp), rest))
    return entries


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--input", required=True, help="TUM-layout folder (has rgb.txt)")
    parser.add_argument("--output", required=True, help="new folder (must not exist)")
    parser.add_argument("--frames", type=int, required=True, help="frames of the long sequence")
    args = parser.parse_args()
    source = os.path.abspath(args.input)
    rgb = read_list(os.path.join(source, "rgb.txt"))
    if len(rgb) < 2:
        sys.exit("--input: rgb.txt needs at least two frames")
    if args.frames < 1:
        sys.exit("--frames: must be >= 1")
    if os.path.exists(args.output):
        sys.exit("--output: %s exists" % args.output)
    interval = (rgb[-1][0] - rgb[0][0]) / (len(rgb) - 1)
    period = rgb[-1][0] - rgb[0][0] + interval
    laps = -(-args.frames // len(rgb))  # ceiling
    os.makedirs(args.output)
    for name in os.listdir(source):
        if name not in LISTS:
            os.symlink(os.path.join(source, name), os.path.join(args.output, name))
    for name in LISTS:
        path = os.path.join(source, name)
        if not os.path.exists(path):
            continue
        entries = read_list(path)
        limit = args.frames if name == "rgb.txt" else None
        with open(os.path.join(args.output, name), "w") as out:
            out.write("# %s replayed %d times (scripts/repeat_sequence.py)\n" % (name, laps))
            written = 0
            for lap in range(laps):
                for stamp, rest in entries:
                    if limit is not None and written == limit:
                        break
                    out.write("%.6f %s\n" % (stamp + lap * period, rest))
                    written += 1


if __name__ == "__main__":
    main()
