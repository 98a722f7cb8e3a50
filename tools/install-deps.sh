#!/usr/bin/env bash
# Installs what ovallab needs from Debian 12's packages (run as root, or through sudo).
#   bash tools/install-deps.sh          what the lab builds and runs with (the quick start)
#   bash tools/install-deps.sh --test   also what the tests use (GoogleTest, Xvfb, xdotool and
#                                       ffmpeg for the window's end-to-end tests, pytest, pandas,
#                                       matplotlib, meshio, Snakemake, poppler's pdftotext,
#                                       desktop-file-validate)
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
pkgs=(build-essential cmake pkg-config libeigen3-dev
      libosmesa6-dev libgl-dev libglfw3-dev libimgui-dev libstb-dev fonts-dejavu-core
      libtomlplusplus-dev libcli11-dev nlohmann-json3-dev zlib1g-dev libhwy-dev
      libcairo2-dev libxml2-dev help2man dpkg-dev
      python3-dev pybind11-dev python3-numpy)
if [ "${1:-}" = "--test" ]; then
  pkgs+=(libgtest-dev xvfb xauth xdotool ffmpeg python3-pytest python3-pandas python3-matplotlib python3-meshio
         snakemake poppler-utils desktop-file-utils)
elif [ -n "${1:-}" ]; then
  echo "install-deps.sh: unknown option '$1' (give nothing, or --test)" >&2
  exit 2
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
