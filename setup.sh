#!/usr/bin/env bash
# Installs wisp's dependencies from Debian's packages and builds into build/.
# Idempotent: packages already present are not reinstalled, an up-to-date build does nothing.
#   ./setup.sh              dependencies + Release build
#   ./setup.sh --with-ros   also the ROS 1 packages and the ROS bridge (WISP_WITH_ROS=ON)
set -euo pipefail
cd "$(dirname "$0")"

WITH_ROS=OFF
for arg in "$@"; do
  case "$arg" in
    --with-ros) WITH_ROS=ON ;;
    -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option '$arg' (expected --with-ros)" >&2; exit 2 ;;
  esac
done

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libceres-dev libopencv-dev libyaml-cpp-dev
  libboost-dev libboost-filesystem-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libssl-dev libpng-dev libzstd-dev libjpeg-dev zlib1g-dev
  clang libclang-rt-14-dev
  # python3 runs the bench/ scripts; numpy and scipy are for wifi_crb.py and
  # wifi_herolab_models.py, matplotlib and yaml for pf_plots.py
  python3 python3-numpy python3-scipy python3-matplotlib python3-yaml
  # a one-node Slurm cluster for the `wisp compare --executor slurm` test (tests/slurm/)
  slurmctld slurmd slurm-client munge
  # headless Chromium opens report.html in the browser test (tests/browser/)
  chromium
)
if [ "$WITH_ROS" = ON ]; then
  # rosbag's headers include Debian's pluginlib, which reaches class_loader, rcpputils,
  # rcutils and ament_index_cpp: their -dev packages are listed so the headers are there.
  PACKAGES+=(ros-core libroscpp-dev libsensor-msgs-dev libimage-transport-dev
             libcv-bridge-dev librosbag-dev libstd-msgs-dev libgeometry-msgs-dev
             libnav-msgs-dev libvisualization-msgs-dev libtf2-msgs-dev pluginlib-dev
             libclass-loader-dev librcpputils-dev librcutils-dev libament-index-cpp-dev
             libtinyxml2-dev)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

GENERATOR=()
command -v ninja >/dev/null && GENERATOR=(-G Ninja)
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build "${GENERATOR[@]}" -DCMAKE_BUILD_TYPE=Release -DWISP_WITH_ROS="$WITH_ROS"
elif [ "$WITH_ROS" = ON ]; then
  cmake -S . -B build -DWISP_WITH_ROS=ON
fi
cmake --build build --parallel "$(nproc)"
echo "setup.sh: built into build/ (try: ./build/wisp run config/sim_corridor.yaml)"
