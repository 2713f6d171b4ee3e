#!/bin/sh
# Apply liggghts_src_patch/ to an unpacked LIGGGHTS-PUBLIC-3.8.0 tree, idempotently.
#   apply.sh LIGGGHTS_ROOT
#   apply.sh --toolchain-only LIGGGHTS_ROOT   a stock build: only the patches without which stock does
#                                             not compile (TOOLCHAIN_PATCHES), no add-on
# - patches/*.patch: applied once; a patch that is already in place is skipped,
#   a patch that neither applies nor is in place stops with an error naming it;
# - addon/kernels/* (the engine-free kernels) and addon/liggghts/* (the LIGGGHTS styles that wrap them):
#   copied into src/ only when their content changed, so an unchanged file keeps its timestamp and make
#   does not rebuild it;
# - style_contact_model_user.whitelist: extra compiled contact-model combinations;
# - then the style headers are regenerated (Make.sh only rewrites changed ones).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
TOOLCHAIN_PATCHES="0001-utils-int_to_string-gcc12.patch 0002-finish-pointer-compare.patch"
toolchain_only=no
if [ "${1:-}" = "--toolchain-only" ]; then toolchain_only=yes; shift; fi
root=${1:?usage: apply.sh [--toolchain-only] LIGGGHTS_ROOT}
src="$root/src"
[ -f "$src/lammps.cpp" ] || { echo "apply.sh: $src is not a LIGGGHTS source tree" >&2; exit 1; }

# Each applied patch is recorded with its checksum in $applied: a later patch may change lines an earlier
# one added, so that the earlier one no longer reverse-applies, and the record (not a dry run) says it is
# in place. A tree without a record entry for a patch falls back to the reverse dry run.
applied="$root/.applied-patches"
touch "$applied"
for p in "$here"/patches/*.patch; do
  [ -e "$p" ] || continue
  name=$(basename "$p")
  if [ "$toolchain_only" = yes ]; then
    case " $TOOLCHAIN_PATCHES " in *" $name "*) ;; *) continue ;; esac
  fi
  sum=$(sha256sum < "$p" | cut -d' ' -f1)
  recorded=$(awk -v n="$name" '$1 == n { print $2 }' "$applied")
  if [ "$recorded" = "$sum" ]; then
    echo "  patch $name: already applied"
  elif [ -n "$recorded" ]; then
    echo "apply.sh: ERROR: patch $name changed since it was applied to $root: remove the tree (make clean) and build again" >&2
    exit 1
  elif patch -d "$root" -p1 -R --dry-run --force -s < "$p" >/dev/null 2>&1; then
    echo "$name $sum" >> "$applied"
    echo "  patch $name: already applied"
  elif patch -d "$root" -p1 --dry-run --force -s < "$p" >/dev/null 2>&1; then
    patch -d "$root" -p1 --force -s --no-backup-if-mismatch < "$p"
    echo "$name $sum" >> "$applied"
    echo "  patch $name: applied"
  else
    echo "apply.sh: ERROR: patch $name does not apply to $root (is this LIGGGHTS 3.8.0?)" >&2
    patch -d "$root" -p1 --dry-run --force < "$p" >&2 || true
    exit 1
  fi
done

install_if_changed() {  # $1 source file, $2 destination file
  if ! cmp -s "$1" "$2"; then cp "$1" "$2"; echo "  updated $(basename "$2")"; fi
}
if [ "$toolchain_only" = no ]; then
  for f in "$here"/addon/kernels/* "$here"/addon/liggghts/*; do
    [ -f "$f" ] && install_if_changed "$f" "$src/$(basename "$f")"
  done
  install_if_changed "$here/style_contact_model_user.whitelist" "$src/style_contact_model_user.whitelist"
  build_name="superquadric drum build"
else
  build_name="stock build"
fi

# Make.sh stamps the build date into version_liggghts.h; keep a fixed text so
# that a no-op rebuild compiles nothing.
cd "$src"
sh Make.sh style >/dev/null
sh Make.sh models >/dev/null
printf '#define LIGGGHTS_VERSION "%s %s, %s"\n' \
  "$(cat version_liggghts_branch.txt)" "$(cat version_liggghts.txt)" "$build_name" > version_liggghts.h.new
if cmp -s version_liggghts.h.new version_liggghts.h.stable 2>/dev/null; then
  cp -p version_liggghts.h.stable version_liggghts.h
  rm -f version_liggghts.h.new
else
  cp version_liggghts.h.new version_liggghts.h
  mv version_liggghts.h.new version_liggghts.h.stable
  touch -r version_liggghts.h version_liggghts.h.stable
fi
