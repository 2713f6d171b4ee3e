#!/bin/sh
# Install what the project needs: Debian packages, then a Python venv from
# requirements.txt. Idempotent: does nothing when everything is in place.
#   deps.sh VENV_DIR
set -eu
venv=${1:?usage: deps.sh VENV_DIR}
top=$(cd "$(dirname "$0")/.." && pwd)
packages="g++ make cmake patch xz-utils dpkg-dev ccache openmpi-bin libopenmpi-dev
  libvtk9-dev libeigen3-dev libjpeg-dev libgtest-dev python3-venv"

missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "deps: installing Debian packages:$missing"
  if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo=sudo; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi

stamp="$venv/.requirements.installed"
if ! cmp -s "$top/requirements.txt" "$stamp" 2>/dev/null; then
  echo "deps: setting up the Python venv in $venv"
  [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
  "$venv/bin/pip" install -q -r "$top/requirements.txt"
  cp "$top/requirements.txt" "$stamp"
fi
