#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine lacks, then configures and builds Release into build/.
# Safe to run again: installed packages are skipped, the build is incremental.
set -euo pipefail
cd "$(dirname "$0")"

APT_PACKAGES=(
  build-essential cmake pkg-config git clang-format help2man man-db
  libeigen3-dev libopenmpi-dev openmpi-bin petsc-dev libsqlite3-dev sqlite3
  nlohmann-json3-dev libcpp-httplib-dev libdlib-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-sklearn python3-jsonschema
  python3-pytest python3-pandas python3-matplotlib python3-pip python3-venv
  chromium
  slurm-wlm slurmctld slurmd slurm-client munge
  wrk
)
# Node.js may already come from elsewhere (e.g. NodeSource); Debian's packages only where it is missing.
command -v npm >/dev/null 2>&1 || APT_PACKAGES+=(nodejs npm)

missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ -f package.json ] && [ ! -d node_modules ] || [ package.json -nt node_modules ]; then
  npm install --no-audit --no-fund --loglevel=error
  touch node_modules
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
