#!/bin/sh
# make bench: cost of a step on the snap-back branch against a step before
# the peak, in the same run. The runs are examples/tension and
# examples/bending (notched specimens of epoxy mortar with the sourced
# values of docs/parameters.md under indirect control on the crack-mouth
# opening; run here without frames, checkpoints or plots), or the files
# given as arguments. From each run.csv: the steps up to the peak force, the
# steps after it, and among those the snap-back steps proper (the platen
# displacement decreasing); per branch the Newton iterations and the wall
# time (step_seconds) per step, and the ratios post-peak / pre-peak. The
# target (issue 14) is a ratio of at most 2.
set -eu
: "${LDPMP:=./ldpmp}"
here=$(cd "$(dirname "$0")/.." && pwd)
[ $# -gt 0 ] || set -- "$here/examples/tension/tension.cfg" "$here/examples/bending/bending.cfg"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-bsnap.XXXXXX")
trap 'rm -rf "$w"' EXIT
for cfg in "$@"; do
echo "snap-back bench: $cfg"
rm -rf "$w/out"
sed -e 's/vtk_every *= *[0-9]*/vtk_every = 0/' \
    -e 's/checkpoint_every *= *[0-9]*/checkpoint_every = 0/' "$cfg" > "$w/run.cfg"
t0=$(date +%s.%N)
"$LDPMP" -q run --no-plot -o "$w/out" "$w/run.cfg"
t1=$(date +%s.%N)
csv=$(ls "$w"/out/*/run.csv)
awk -F, -v wall="$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" '
NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i;
          for (i = 1; i <= NF; i++) if ($i ~ /_force_N$/) fc = i;
          for (i = 1; i <= NF; i++) if ($i ~ /_disp_m$/) uc = i; next }
{ n++; f[n] = $(fc); f[n] = f[n] < 0 ? -f[n] : f[n]; u[n] = $(uc); u[n] = u[n] < 0 ? -u[n] : u[n];
  it[n] = $(c["newton_iterations"]); s[n] = $(c["step_seconds"]); cut[n] = $(c["step_cuts"]);
  if (f[n] > fmax) { fmax = f[n]; pk = n } }
END {
  for (k = 1; k <= n; k++) {
    if (k <= pk) { a++; ai += it[k]; as += s[k]; ac += cut[k] }
    else { b++; bi += it[k]; bs += s[k]; bc += cut[k];
           if (u[k] < u[k - 1]) { sb++; si += it[k]; ss += s[k] } } }
  printf "csv,snapback,steps,%d,pre_peak,%d,post_peak,%d,snap_back,%d,peak_N,%.6g,run_s,%.3g\n", n, a, b, sb, fmax, wall
  if (a == 0 || b == 0) { print "snapback: the run has no post-peak steps"; exit 1 }
  printf "csv,snapback,pre_peak,iterations_per_step,%.4g,seconds_per_step,%.4g,cuts,%d\n", ai / a, as / a, ac
  printf "csv,snapback,post_peak,iterations_per_step,%.4g,seconds_per_step,%.4g,cuts,%d\n", bi / b, bs / b, bc
  if (sb > 0) printf "csv,snapback,snap_back,iterations_per_step,%.4g,seconds_per_step,%.4g\n", si / sb, ss / sb
  printf "  %d steps (peak %.4g N at step %d; %d post-peak steps, %d of them with the platen moving back)\n", n, fmax, pk, b, sb
  printf "  Newton iterations per step: pre-peak %.3g, post-peak %.3g: ratio %.2f (target <= 2)\n", ai / a, bi / b, (bi / b) / (ai / a)
  printf "  wall time per step:         pre-peak %.3g s, post-peak %.3g s: ratio %.2f (target <= 2)\n", as / a, bs / b, (bs / b) / (as / a)
  if (sb > 0) printf "  snap-back steps alone: %.3g iterations, %.3g s per step: ratios %.2f, %.2f\n", si / sb, ss / sb, (si / sb) / (ai / a), (ss / sb) / (as / a)
}' "$csv"
done
