#!/bin/sh
# The main job: a small periodic drum of sigma = 1.5 spheroids at the paper's fill
# level (360 particles of r_eq = 2 mm fill 21.3 % of a 60 mm x 20 mm slice, as the
# paper's 10000 fill its 200 mm x 50 mm drum), then its Lacey curve, mixing rate,
# snapshots and energies in OUT (default results/demo).
#   mk/demo.sh [OUT] [-var NAME VALUE ...]   (env: NP ranks, MODEL, PYTHON)
# Extra -var pairs come first, so they override the demo's defaults below.
set -eu
out=${1:-results/demo}
[ $# -gt 0 ] && shift
np=${NP:-2}
model=${MODEL:-addon}
python=${PYTHON:-.venv/bin/python}
run="$out/run"
mkdir -p "$run"
rm -f "$run"/dump.*.txt "$run"/settled.restart "$run"/filled.restart

echo "demo: $model model, $np MPI ranks; LIGGGHTS logs in $run/log.bed.liggghts and $run/log.rotate.liggghts"
# run_stage NAME VAR VALUE ...: one LIGGGHTS run of the demo's deck, its progress lines echoed; exits on failure
run_stage() {
  name=$1
  shift
  mpirun -np "$np" build/liggghts -in inputs/in.drum_periodic -log "$run/log.$name.liggghts" \
    "$@" -var out "$run" -var model "$model" \
    -var N 360 -var sigma 1.5 -var D 0.06 -var L 0.02 -var drum_wall primitive \
    -var E 5e6 -var rpm 40 -var revolutions 3 -var fill_time 0.4 -var settle_time 0.2 \
    -var dump_every_s 0.05 -var thermo_every 20000 > "$run/screen.$name.txt" 2>&1 &
  liggghts_pid=$!
  # progress: echo the stage lines and the progress lines (lib/progress.in) with their headers
  sleep 1
  tail -n +1 -f "$run/screen.$name.txt" --pid "$liggghts_pid" |
    grep --line-buffered -E '^ +Step |^(fill|settle|rotate|WARNING|ERROR)' &
  status=0
  wait "$liggghts_pid" || status=$?
  if [ "$status" -ne 0 ]; then
    echo "demo: ERROR: LIGGGHTS exited with status $status; its output is in $run/screen.$name.txt" >&2
    exit "$status"
  fi
}
start=$(date +%s.%N)
# two runs, so that each stage has its processor grid (lib/drum.in): the bed is filled and settled
# between vertical planes, the drum turns between axial slabs
run_stage bed "$@" -var stop_after settle
run_stage rotate "$@" -var start rotate
wall=$(awk -v start="$start" -v end="$(date +%s.%N)" 'BEGIN { printf "%.1f", end - start }')

# dump steps count from the start of rotation, so t0 = 0 and the first frame is the settled bed (C0);
# rpm, sigma, model, dt and the drum radius come from the run's run_info.json; the summary's
# mixing_rate_per_s is the paper's R_m (I0 = 0, If = 1), see postprocess/README.md
"$python" -m postprocess demo-report --dumps "$run/dump.*.txt" --out "$out" --t0 0 --wall-time "$wall"
