#!/usr/bin/env bash
# Installs the Debian 12 packages oris builds and tests with, and the npm packages of the interop tests
# (tests/interop: the Khronos glTF validator and glTF Transform, pinned by its package-lock.json).
# Does nothing when all are present.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(
  build-essential cmake pkg-config xz-utils
  libeigen3-dev libtinygltf-dev libdraco-dev nlohmann-json3-dev libstb-dev
  libglfw3-dev libosmesa6-dev libimgui-dev libpng-dev libopencv-dev libopencv-contrib-dev
  libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth
  slurm-wlm munge jq
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# node and npm: Debian's nodejs and npm, unless another install already provides the commands.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The interop tests' npm packages, exactly as locked; again only when the lock file changed.
lock=tests/interop/package-lock.json
stamp=tests/interop/node_modules/.oris-installed-lock.sha256
want="$(sha256sum "$lock" | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null || true)" != "$want" ]; then
  echo "install-deps: npm ci --prefix tests/interop"
  if npm ci --prefix tests/interop --no-audit --no-fund --loglevel=error; then
    echo "$want" >"$stamp"
  elif [ "${ORIS_REQUIRE_DATA:-}" = "1" ]; then
    echo "install-deps: npm ci failed (ORIS_REQUIRE_DATA=1: the interop tests need these packages)" >&2
    exit 1
  else
    echo "install-deps: npm ci failed (no npm registry?): the interop tests will skip and say so" >&2
  fi
fi
