#!/bin/sh
# make paraview-check: the ParaView series opened by a real ParaView (tests/paraview).
# Debian's python3-paraview conflicts with python3-vtk9, which the build's libvtk9-dev needs, so
# ParaView is installed for the check only: paraview, python3-paraview, xvfb and xauth go in (apt-get
# removes libvtk9-dev), the tests run, then ParaView goes and libvtk9-dev comes back, whatever the
# tests gave. build/liggghts keeps running meanwhile (the VTK runtime libraries stay).
#   paraview_check.sh PYTHON
set -eu
python=${1:?usage: paraview_check.sh PYTHON}
if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo=sudo; fi
apt() { DEBIAN_FRONTEND=noninteractive $sudo apt-get "$@" -y -qq --no-install-recommends >/dev/null; }

echo "paraview-check: installing paraview python3-paraview xvfb xauth (libvtk9-dev is put back after)"
$sudo apt-get update -qq
apt install paraview python3-paraview xvfb xauth
status=0
SQDRUM_PARAVIEW_TEST=1 "$python" -m pytest -q tests/paraview || status=$?
echo "paraview-check: removing ParaView, reinstalling libvtk9-dev"
apt remove paraview python3-paraview
apt install libvtk9-dev
exit $status
