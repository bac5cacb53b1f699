#!/usr/bin/env bash
# Installs the Debian packages midhmi needs, only those that are missing.
# Idempotent and silent when everything is present. Usage:
#   scripts/install-deps.sh            build and test dependencies
#   scripts/install-deps.sh --python   also Debian's PyTorch (fixtures, torch comparison, midhmi.torch.ddp)
#   scripts/install-deps.sh --browser  also Chromium (the report's browser test)
#   scripts/install-deps.sh --fuzz     also clang's sanitizer and libFuzzer runtimes
#   scripts/install-deps.sh --fastdds  also Fast DDS (test_ros2's interoperation test with ROS 2's default DDS)
set -euo pipefail

# python3-dev, pybind11-dev, python3-numpy and python3-pytest: the Python
# package midhmi (docs/python.md) and its tests.
packages=(build-essential cmake pkg-config libeigen3-dev libceres-dev nlohmann-json3-dev
          libhdf5-dev libsodium-dev libgtest-dev libgmock-dev libbenchmark-dev
          cyclonedds-dev cyclonedds-tools  # ROS 2 topics: Cyclone DDS and its idlc
          python3-dev pybind11-dev python3-numpy python3-pytest
          libcpp-httplib-dev               # the console's web server
          doxygen)                         # make docs, the api_docs test
for arg in "$@"; do
  case "$arg" in
    --python)  packages+=(python3-torch python3-h5py) ;;
    --browser) packages+=(chromium) ;;
    --fuzz)    packages+=(clang libclang-rt-14-dev) ;;
    --fastdds) packages+=(libfastrtps-dev) ;;
    *) echo "install-deps.sh: unknown option '$arg'" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "install-deps.sh: installing ${missing[*]}" >&2
sudo=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps.sh: need root or sudo to install ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
# Refresh the package lists only when an install fails on stale ones.
if ! $sudo apt-get install -y -q --no-install-recommends "${missing[@]}" >/tmp/midhmi-apt.log 2>&1; then
  $sudo apt-get update -q >/tmp/midhmi-apt.log 2>&1
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}" >>/tmp/midhmi-apt.log 2>&1 ||
    { cat /tmp/midhmi-apt.log >&2; exit 1; }
fi
