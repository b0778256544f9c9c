#!/usr/bin/env bash
# Installs the Debian 12 packages oris builds and tests with. Does nothing when all are present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config xz-utils
  libeigen3-dev libtinygltf-dev libdraco-dev nlohmann-json3-dev libstb-dev
  libglfw3-dev libosmesa6-dev libimgui-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
