#!/usr/bin/env bash
# Downloads and extracts the TUM RGB-D sequences of the DropD-SLAM paper's tables (nine fr1 static
# sequences, three fr3 walking sequences) into DIR, for `dropd bench tum --root DIR`.
# Idempotent: a sequence whose folder already has rgb.txt and groundtruth.txt is skipped, partial
# downloads are resumed, and archives are removed after a successful extraction (--keep keeps them).
# Not run in CI (the archives are several GB in total).
#
#   scripts/download_tum.sh DIR                 # all twelve
#   scripts/download_tum.sh DIR fr1_xyz fr3_walking_xyz
#   scripts/download_tum.sh --list
set -euo pipefail

BASE_URL="${TUM_BASE_URL:-https://cvg.cit.tum.de/rgbd/dataset}"
SEQUENCES=(fr1_360 fr1_desk fr1_desk2 fr1_floor fr1_plant fr1_room fr1_rpy fr1_teddy fr1_xyz
           fr3_walking_xyz fr3_walking_rpy fr3_walking_halfsphere)

usage() {
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
  exit "${1:-0}"
}

keep=0
dir=""
chosen=()
for arg in "$@"; do
  case "$arg" in
    -h|--help) usage 0 ;;
    --list) printf '%s\n' "${SEQUENCES[@]}"; exit 0 ;;
    --keep) keep=1 ;;
    -*) echo "unknown option $arg" >&2; usage 2 ;;
    *) if [[ -z "$dir" ]]; then dir="$arg"; else chosen+=("$arg"); fi ;;
  esac
done
[[ -n "$dir" ]] || usage 2
[[ ${#chosen[@]} -gt 0 ]] || chosen=("${SEQUENCES[@]}")

fetch() {  # url target: resumable, to target.part first
  if command -v curl > /dev/null; then
    curl --fail --location --continue-at - --output "$2.part" "$1"
  elif command -v wget > /dev/null; then
    wget --continue --output-document="$2.part" "$1"
  else
    echo "need curl or wget" >&2
    exit 1
  fi
  mv "$2.part" "$2"
}

mkdir -p "$dir"
for seq in "${chosen[@]}"; do
  case "$seq" in
    fr1_*) camera=freiburg1 ;;
    fr3_*) camera=freiburg3 ;;
    *) echo "unknown sequence '$seq' (see --list)" >&2; exit 2 ;;
  esac
  name="rgbd_dataset_${camera}_${seq#fr?_}"
  if [[ -f "$dir/$name/rgb.txt" && -f "$dir/$name/groundtruth.txt" ]]; then
    echo "$name: present, skipped"
    continue
  fi
  archive="$dir/$name.tgz"
  if [[ ! -f "$archive" ]]; then
    echo "$name: downloading $BASE_URL/$camera/$name.tgz"
    fetch "$BASE_URL/$camera/$name.tgz" "$archive"
  fi
  echo "$name: extracting"
  tar -xzf "$archive" -C "$dir"
  if [[ ! -f "$dir/$name/rgb.txt" ]]; then
    echo "$name: archive did not contain $name/rgb.txt" >&2
    exit 1
  fi
  [[ $keep -eq 1 ]] || rm -f "$archive"
done
echo "done: dropd bench tum --root $dir"
