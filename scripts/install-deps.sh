#!/usr/bin/env bash
# Installs every dependency Strider needs on Debian 12 (run as root or with
# sudo available). Safe to run again: apt-get skips what is installed.
set -euo pipefail
packages=(
  g++ cmake make pkg-config
  libode-dev libeigen3-dev libpugixml-dev libboost-dev libsqlite3-dev libssl-dev
  nlohmann-json3-dev         # JSON output and reading JSON records
  libcli11-dev               # the executables' command-line parser
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev   # libFuzzer targets
  iproute2                   # network-namespace tests
  python3-matplotlib python3-numpy python3-pil   # strider report's figures and GIFs (run by /usr/bin/python3)
  slurm-wlm munge sqlite3    # the Slurm job-array test (tests/cluster): a one-node cluster, its DB checks
  python3 python3-yaml       # the offline check of the Kubernetes manifests (tests/cluster)
  chromium                   # the dashboard's browser test (headless: --dump-dom, --screenshot)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
