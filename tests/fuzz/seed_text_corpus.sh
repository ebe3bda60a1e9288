#!/usr/bin/env bash
# Seeds the fuzz targets of text input: fuzz_config_loader from the repository's own configs
# (always there), fuzz_text_readers and fuzz_dataset_readers from crops of the real files in
# DATA_DIR (the first lines of each, a few KiB; skipped with a message when DATA_DIR is absent),
# fuzz_plugin_descriptor from the descriptors the shipped plugins declare. Everything is
# written under CORPUS_DIR (the fuzz build tree), never into the repository.
#   seed_text_corpus.sh SOURCE_DIR DATA_DIR CORPUS_DIR
set -euo pipefail
src=$1 data=$2 corpus=$3

# crop FILE LINES BYTES OUT: FILE's first LINES whole lines, stopping before BYTES bytes.
crop() {
  awk -v lines="$2" -v max="$3" '{ n += length($0) + 1; if (NR > lines || n > max) exit; print }' \
    "$1" > "$4"
}

# ---- fuzz_config_loader: main.yaml NUL a.yaml NUL b.yaml NUL --set lines (its input format).
# A config's `include:` is pointed at a.yaml (and that file's at b.yaml), the fuzzer's names
# for the included files, and the included files' text follows.
include_of() { sed -n 's/^include:[[:space:]]*//p' "$1" | head -n 1 | tr -d "\"'"; }
cfg=$corpus/fuzz_config_loader
mkdir -p "$cfg"
n=0
for f in "$src"/config/*.yaml "$src"/config/*/*.yaml; do
  [ -f "$f" ] || continue
  parts=("$f")
  inc=$(include_of "$f")
  if [ -n "$inc" ] && [ -f "$(dirname "$f")/$inc" ]; then
    parts+=("$(dirname "$f")/$inc")
    inc2=$(include_of "${parts[1]}")
    [ -n "$inc2" ] && [ -f "$(dirname "${parts[1]}")/$inc2" ] && parts+=("$(dirname "${parts[1]}")/$inc2")
  fi
  name=$(basename "$(dirname "$f")")_$(basename "$f" .yaml)
  for sets in "" "run.seed=7
estimator={type: graph, window: 5}"; do
    {
      sed 's/^include:.*/include: a.yaml/' "${parts[0]}"; printf '\0'
      [ ${#parts[@]} -gt 1 ] && sed 's/^include:.*/include: b.yaml/' "${parts[1]}"; printf '\0'
      [ ${#parts[@]} -gt 2 ] && cat "${parts[2]}"; printf '\0'
      printf '%s' "$sets"
    } > "$cfg/$name${sets:+_set}"
    n=$((n + 1))
  done
done
echo "seed_text_corpus: fuzz_config_loader: $n seeds from $src/config"

# ---- fuzz_plugin_descriptor: the shipped plugins' descriptors, in the target's byte layout
# (no null pointers, terminated strings, the kind as 4 bytes, name NUL version NUL summary).
desc=$corpus/fuzz_plugin_descriptor
mkdir -p "$desc"
n=0
kind_code() { case $1 in kSource) echo 0 ;; kSensor) echo 1 ;; kCodec) echo 2 ;; *) echo 3 ;; esac; }
while IFS=$'\t' read -r kind name version summary; do
  printf "\\x00\\x00\\x$(printf %02x "$(kind_code "$kind")")\\x00\\x00\\x00%s\\0%s\\0%s" \
    "$name" "$version" "$summary" > "$desc/$name"
  n=$((n + 1))
done < <(grep -rh -A2 --include='*.cpp' '^WISP_PLUGIN(' "$src/plugins" | tr -d '\n' |
           sed 's/WISP_PLUGIN(/\n/g' |
           sed -n 's/^[^,]*, *wisp::PluginKind::\(k[A-Za-z]*\), *"\([^"]*\)", *"\([^"]*\)", *"\([^"]*\)".*/\1\t\2\t\3\t\4/p')
echo "seed_text_corpus: fuzz_plugin_descriptor: $n seeds from the plugins' WISP_PLUGIN lines"

# ---- the readers of data files: crops of the real ones.
if [ ! -d "$data" ]; then
  echo "seed_text_corpus: $data absent: fuzz_text_readers and fuzz_dataset_readers start" \
       "without seeds from real data"
  exit 0
fi
text=$corpus/fuzz_text_readers dataset=$corpus/fuzz_dataset_readers
mkdir -p "$text" "$dataset"
n=0
seed() {  # seed TARGET_DIR NAME FILE LINES BYTES
  if [ -f "$3" ]; then
    crop "$3" "$4" "$5" "$1/$2"
    n=$((n + 1))
  else
    echo "seed_text_corpus: $3 absent: skipped"
  fi
}
# TUM (t tx ty tz qx qy qz qw, with # comments) and KITTI (3x4 matrices) trajectories.
for f in freiburg1_xyz-groundtruth freiburg1_xyz-rgbdslam fr2_desk_groundtruth fr2_desk_ORB \
         KITTI_00_gt KITTI_00_ORB; do
  seed "$text" "$f" "$data/traj/$f.txt" 30 4096
done
# wifi_csv's ground truth is a TUM file too.
seed "$dataset" tum_fr1_xyz "$data/traj/freiburg1_xyz-groundtruth.txt" 30 4096
# ILC path files: the header and the first lines of each record type in file order (a crop of
# the file's head would hold only IMU lines), and the plain head.
for site in ilc-site1-F2 ilc-site2-F4; do
  dir=$data/wifi/$site/path_data_files
  [ -d "$dir" ] || { echo "seed_text_corpus: $dir absent: skipped"; continue; }
  for f in $(ls "$dir" | head -n 2); do
    awk -F'\t' '/^#/ { print; next } { if (seen[$2]++ < 12) print }' "$dir/$f" |
      head -c 8192 > "$dataset/${site}_${f%.txt}_types"
    seed "$dataset" "${site}_${f%.txt}_head" "$dir/$f" 40 4096
    # The same walk's WiFi lines in wifi_csv's layout (t,bssid,rssi_dbm,freq_mhz,ssid,age_s).
    { echo "t,bssid,rssi_dbm,freq_mhz,ssid,age_s"
      awk -F'\t' '$2 == "TYPE_WIFI" && k++ < 40 {
        gsub(/,/, " ", $3)
        printf "%.3f,%s,%s,%s,%s,%.3f\n", $1 / 1000, $4, $5, $6, $3, ($1 - $7) / 1000 }' "$dir/$f"
    } > "$dataset/${site}_${f%.txt}_wifi_csv"
    n=$((n + 3))
  done
done
# UJIIndoorLoc: the header (520 WAP columns) and a few rows.
seed "$dataset" uji_training "$data/wifi/ujiindoorloc/trainingData.csv" 5 16384
seed "$dataset" uji_validation "$data/wifi/ujiindoorloc/validationData.csv" 5 16384
# herolab datalogs.
seed "$dataset" herolab_1 "$data/wifi/herolab-robot/Dataset1.datalog" 20 4096
seed "$dataset" herolab_6 "$data/wifi/herolab-robot/Dataset6.datalog" 20 4096
# 7-Scenes: a pose (4x4) and the intrinsics (3x3), small files taken whole.
seed "$dataset" 7scenes_pose0 "$data/rgbd/7scenes/frame-000000.pose.txt" 10 4096
seed "$dataset" 7scenes_pose300 "$data/rgbd/7scenes/frame-000300.pose.txt" 10 4096
seed "$dataset" 7scenes_intrinsics "$data/rgbd/7scenes/camera-intrinsics.txt" 10 4096
echo "seed_text_corpus: fuzz_text_readers, fuzz_dataset_readers: $n crops of $data"
