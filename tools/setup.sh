#!/usr/bin/env bash
# Installs exactly the Debian 12 packages Kestrel's build, tests and plots need.
# Idempotent: when everything is present it only checks, which takes a second.
set -euo pipefail
packages=(
  cmake g++ make pkg-config ccache git
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libnanoflann-dev
  libpcl-dev liboctomap-dev libompl-dev libceres-dev libembree-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy python3-yaml
  libwebsocketpp-dev libboost-dev libzstd-dev liblz4-dev zlib1g-dev
  librosbag-dev libsensor-msgs-dev  # ROS 1 bags for the offline tools and replay (tools/recordings)
  libpcap-dev  # the ouster LiDAR input: pcap captures (plugins/hardware/ouster)
  clang libclang-rt-14-dev  # the fuzz targets (tools/fuzz.sh): libFuzzer and the sanitizers' runtimes
  ompl-demos  # ompl_benchmark_statistics reads kestrel compare's OMPL benchmark logs (docs/comparisons.md)
  slurm-wlm munge  # the single-node Slurm that tests/campaign_slurm.sh brings up (docs/campaigns.md)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# Node.js and npm: Debian's, unless the machine already has a node and npm of
# its own (installing Debian's npm over another Node.js breaks apt).
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "setup: installing nodejs npm"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm
fi
# The operator-console and MCAP tests use Foxglove's own JavaScript clients,
# pinned by tests/js/package-lock.json (npm ci: exactly those versions).
js="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/js"
if [ ! -d "$js/node_modules" ] || [ "$js/package-lock.json" -nt "$js/node_modules/.package-lock.json" ]; then
  echo "setup: npm ci in tests/js"
  (cd "$js" && npm ci --no-audit --no-fund --loglevel=error)
fi
