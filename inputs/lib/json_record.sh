#!/bin/sh
# A JSON object of KEY VALUE pairs, written whole to FILE (through FILE.part), for the decks' records
# (lib/run_info.in, lib/drum.in). LIGGGHTS' print leaves ${...} inside double quotes as it is, so a deck
# cannot write JSON strings itself; here a value that reads as a number is written as one, any other
# as a string.
#   json_record.sh FILE KEY VALUE [KEY VALUE ...]
set -eu
file=${1:?usage: json_record.sh FILE KEY VALUE ...}
shift
[ $(($# % 2)) -eq 0 ] || { echo "json_record.sh: KEY without VALUE" >&2; exit 2; }
{
  printf '{'
  separator=""
  while [ $# -gt 0 ]; do
    key=$1 value=$2
    shift 2
    if printf '%s\n' "$value" | grep -Eqx '[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?'; then
      printf '%s"%s": %s' "$separator" "$key" "$value"
    else
      escaped=$(printf '%s' "$value" | sed 's/\\/\\\\/g; s/"/\\"/g')
      printf '%s"%s": "%s"' "$separator" "$key" "$escaped"
    fi
    separator=", "
  done
  printf '}\n'
} > "$file.part"
mv "$file.part" "$file"
