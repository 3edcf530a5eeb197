#!/usr/bin/env bash
# Installs the Debian packages rcap needs. As root it runs apt-get; otherwise it
# prints the apt-get line to run. Downloads nothing but Debian packages.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libmujoco-dev libmujoco-samples      # MuJoCo 2.2.2 (+ mujoco-testspeed for benchmarks)
  libqhull-dev                         # its CMake config names /usr/include/libqhull_r
  libeigen3-dev
  libhdf5-dev
  libboost-program-options-dev
  libgtest-dev googletest
  librandom123-dev
  python3-matplotlib python3-h5py python3-numpy python3-pandas
  python3-yaml                         # tests/ci: the scheduled workflow file is checked
  slurmctld slurmd slurm-client munge  # a one-node Slurm cluster for the pipeline test (docs/SCALE.md)
  libosmesa6-dev libpng-dev ffmpeg     # rcap-render: headless MuJoCo frames, PNG, MP4 and GIF
  libompl-dev                          # rcap-ompl-est: the cross-check against OMPL 1.5.2 (optional target)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} Debian packages present" >&2
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}" >&2
  echo "setup: run as root:  apt-get update && apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi

echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done" >&2
