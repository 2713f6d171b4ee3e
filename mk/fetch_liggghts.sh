#!/bin/sh
# Fetch LIGGGHTS 3.8.0 from Debian's source package and unpack it.
#   fetch_liggghts.sh BUILD_DIR [DEST_DIR]
# Keeps the tarball in BUILD_DIR/download and leaves DEST_DIR/LIGGGHTS-PUBLIC-3.8.0 (DEST_DIR defaults to
# BUILD_DIR). No host name is written anywhere:
# deb-src entries are derived from the machine's own apt sources.
set -eu
build=${1:?usage: fetch_liggghts.sh BUILD_DIR [DEST_DIR]}
dest=$(mkdir -p "${2:-$build}" && cd "${2:-$build}" && pwd)
tarball=liggghts_3.8.0+repack1.orig.tar.xz
sha256=c18721d9a870c5170f03b91e4f1ffe13335c66ed1f0ff2c64ebd3be91c37867a
mkdir -p "$build/download"
cd "$build/download"

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

have_tarball() { [ -f "$tarball" ] && echo "$sha256  $tarball" | sha256sum -c --status; }

if ! have_tarball; then
  if ! grep -rqsE '^(Types:.*deb-src|deb-src )' /etc/apt/sources.list /etc/apt/sources.list.d/; then
    echo "fetch: enabling deb-src entries derived from the existing apt sources"
    for f in /etc/apt/sources.list.d/*.sources; do
      [ -f "$f" ] || continue
      sed 's/^Types:.*/Types: deb-src/' "$f" | as_root tee "/etc/apt/sources.list.d/src-$(basename "$f")" >/dev/null
    done
    if [ -f /etc/apt/sources.list ]; then
      sed -n 's/^deb /deb-src /p' /etc/apt/sources.list | as_root tee /etc/apt/sources.list.d/src-sources.list >/dev/null
    fi
    as_root apt-get update -qq
  fi
  # Debian's patch tarball for this package answers 404, so apt-get exits
  # non-zero even though the orig tarball arrives; the checksum decides.
  apt-get source --download-only liggghts >apt-source.log 2>&1 || true
  have_tarball || { echo "fetch: ERROR: $tarball missing or checksum mismatch (see $build/download/apt-source.log)" >&2; exit 1; }
fi
echo "fetch: $tarball sha256 OK"
if [ ! -f "$dest/LIGGGHTS-PUBLIC-3.8.0/src/lammps.cpp" ]; then
  tar xJf "$tarball" -C "$dest"
  echo "fetch: unpacked $dest/LIGGGHTS-PUBLIC-3.8.0"
fi
