#!/usr/bin/env bash
# Position-filter bandwidth and q against tracking error and robustness (docs/sil.md).
#
#   host_sim/sweep_filter.sh [path/to/sdre-sil] [tradeoff|grid|floor] [extra sdre-sil options]
#
# tradeoff (default): for each (position filter Hz, q) pair, r = 1, the paper scenario's metrics
#   (0.04 m, 1 Hz, noise on, seed 1) and the worst ratio max error / bound over the grid below.
# grid: the robustness grid at the given options, one row per sine: max error, the bound
#   peak speed x 45 ms + 1 mm, their ratio, lag, max |u|; then the worst ratio.
# floor: the static error the valve dead band leaves: a ramp to 10 mm in 1 s, then a 4.5 s hold,
#   noise off; the error y - y_d at the end, for q = 5e5, 1e6, 2e6 (SWEEP_QS replaces them).
# The grid: amplitudes 0.005 0.01 0.02 0.04 0.1 0.15 m x frequencies 0.1 0.2 0.5 1 2 3 Hz, the
#   sines of peak speed 2 pi A f <= 0.6 m/s (the valve's capacity at 60 bar; 29 sines).
# Extra options go to every run, e.g. --plant-param vep=0.55 (a wider plant dead band).
# SWEEP_PAIRS="hz:q hz:q ..." replaces the tradeoff pairs; SWEEP_AMPLITUDES, SWEEP_FREQUENCIES
# and SWEEP_MAX_SPEED (m/s) replace the grid.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
sil=$root/build/bin/sdre-sil
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ] && [ "$1" != tradeoff ] && [ "$1" != grid ] &&
  [ "$1" != floor ]; then
  sil=$1
  shift
fi
mode=tradeoff
if [ $# -gt 0 ] && { [ "$1" = tradeoff ] || [ "$1" = grid ] || [ "$1" = floor ]; }; then
  mode=$1
  shift
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

amplitudes=${SWEEP_AMPLITUDES:-"0.005 0.01 0.02 0.04 0.1 0.15"}
frequencies=${SWEEP_FREQUENCIES:-"0.1 0.2 0.5 1 2 3"}
max_speed=${SWEEP_MAX_SPEED:-0.6}
pairs=${SWEEP_PAIRS:-"50:5e5 50:1e6 80:1e6 120:1e6 160:1e6 200:1e6 120:8e5 160:5e5 160:8e5 160:2e6"}

field() { sed -n "s/^  \"$1\": \\(.*\\),\$/\\1/p" "$2"; }

# One run; prints "max_error bound lag max_u holds faults p2p"; stops the sweep when it fails.
run() {
  rm -f "$tmp/m.json"
  "$sil" --quiet --metrics "$tmp/m.json" "$@" || {
    echo "sweep_filter: sdre-sil $* failed" >&2
    exit 1
  }
  echo "$(field max_abs_error_m "$tmp/m.json") $(field error_bound_m "$tmp/m.json")" \
    "$(field phase_lag_s "$tmp/m.json") $(field max_abs_u_V "$tmp/m.json")" \
    "$(field gain_holds "$tmp/m.json") $(field faults "$tmp/m.json")" \
    "$(field p2p_error_m "$tmp/m.json")"
}

in_capacity() {
  awk -v a="$1" -v f="$2" -v v="$max_speed" 'BEGIN { exit !(2 * 3.14159265358979 * a * f <= v) }'
}

# The grid at the options "$@": one line per sine "amplitude frequency error bound lag u faults".
grid_lines() {
  local a f d line
  for a in $amplitudes; do
    for f in $frequencies; do
      in_capacity "$a" "$f" || continue
      # 5 s and at least 5 periods; the metrics skip the first period
      d=$(awk -v f="$f" 'BEGIN { d = 5 / f; print (d > 5 ? d : 5) }')
      line=$(run --amplitude "$a" --frequency "$f" --duration "$d" "$@")
      echo "$a $f $line"
    done
  done
}

if [ "$mode" = grid ]; then
  echo "| amplitude (m) | frequency (Hz) | peak speed (mm/s) | max error (mm) | bound (mm) | ratio | lag (ms) | max abs u (V) | faults |"
  echo "|---|---|---|---|---|---|---|---|---|"
  grid_lines "$@" >"$tmp/grid"
  awk '{
    printf "| %s | %s | %.1f | %.2f | %.2f | %.2f | %.1f | %.2f | %d |\n", $1, $2,
           1e3 * 2 * 3.14159265358979 * $1 * $2, 1e3 * $3, 1e3 * $4, $3 / $4, 1e3 * $5, $6, $8
    r = $3 / $4
    if (r > worst) { worst = r; wa = $1; wf = $2 }
  } END { printf "\nworst ratio %.2f at %s m, %s Hz\n", worst, wa, wf }' "$tmp/grid"
  exit 0
fi

if [ "$mode" = floor ]; then
  printf 'time_s,position_m\n0,0\n0.5,0\n1.5,0.01\n6,0.01\n' >"$tmp/hold.csv"
  echo "| q (r = 1) | static error (mm) | spool ve (V) | command u (V) | k_ve | k_pl (V/Pa) | P_L (bar) |"
  echo "|---|---|---|---|---|---|---|"
  for q in ${SWEEP_QS:-5e5 1e6 2e6}; do
    # noise off and at rest: no reading toggles, so the frozen-reading check is off
    "$sil" --quiet --trajectory "$tmp/hold.csv" --noise off --frozen-ticks 0 --q "$q" --r 1 \
      --log "$tmp/hold_log.csv" "$@" || {
      echo "sweep_filter: sdre-sil failed at q = $q" >&2
      exit 1
    }
    # columns: 2 y_ref, 14 y_true, 15 pl_true, 17 ve_true, 19 u, 23 k_pl, 25 k_ve
    tail -n 1 "$tmp/hold_log.csv" | awk -F, -v q="$q" '{
      printf "| %s | %.3f | %.3f | %.3f | %.3f | %.3g | %.2f |\n", q, 1e3 * ($14 - $2), $17, $19,
             $25, $23, $15 / 1e5
    }'
  done
  exit 0
fi

echo "| position filter (Hz) | q (r = 1) | max error (mm) | p2p difference (mm) | phase lag (ms) | gain holds | worst err/bound on the grid |"
echo "|---|---|---|---|---|---|---|"
for pair in $pairs; do
  hz=${pair%%:*}
  q=${pair#*:}
  line=$(run --scenario paper-sine --position-filter-hz "$hz" --q "$q" --r 1 "$@")
  read -r e _ l _ h _ p <<<"$line"
  grid_lines --position-filter-hz "$hz" --q "$q" --r 1 "$@" >"$tmp/grid"
  worst=$(awk '{ r = $3 / $4; if (r > w) { w = r; a = $1; f = $2 } }
               END { printf "%.2f (%s m, %s Hz)", w, a, f }' "$tmp/grid")
  awk -v hz="$hz" -v q="$q" -v e="$e" -v p="$p" -v l="$l" -v h="$h" -v w="$worst" 'BEGIN {
    printf "| %s | %s | %.2f | %.2f | %.1f | %d | %s |\n", hz, q, 1e3 * e, 1e3 * p, 1e3 * l, h, w
  }'
done
