#!/bin/sh
# Study 04 driver: one elastic lattice run per (split, nu or alpha, eps_V
# option), then analyse.py measures E and nu and prints the CHECK lines.
# Environment from verification/run.sh: STUDY_SRC, STUDY_OUT, STUDY_FIGDIR,
# STUDY, LDPMP, PYTHON_VTK.
set -u
runs=$STUDY_OUT/runs.txt
: > "$runs"
one() { # one NAME SPLIT NU ALPHA VOLSTRAIN [TIMEOUT_S]
  if [ "$2" = vd ]; then elastic="nu = $3;"; else elastic="alpha = $4;"; fi
  sed -e "s|@SPLIT@|$2|; s|@ELASTIC@|$elastic|; s|@VOLSTRAIN@|$5|" \
      -e "s|@OUT@|$STUDY_OUT/runs|; s|@NAME@|$1|" \
      "$STUDY_SRC/specimen.cfg.in" > "$STUDY_OUT/$1.cfg"
  t0=$(date +%s)
  rc=0
  timeout "${6:-600}" "$LDPMP" -q run --no-plot --overwrite "$STUDY_OUT/$1.cfg" > "$STUDY_OUT/$1.log" 2>&1 || rc=$?
  t1=$(date +%s)
  if [ $rc -eq 0 ]; then
    echo "$1 $2 $3 $4 $5 ok $((t1 - t0))" >> "$runs"
  else
    echo "$1 $2 $3 $4 $5 failed $((t1 - t0))" >> "$runs"
    if [ $rc -eq 124 ]; then
      echo "NOTE|run $1 stopped after the ${6:-600} s time limit ($((t1 - t0)) s)"
    else
      echo "NOTE|run $1 failed (exit $rc): $(tail -n 1 "$STUDY_OUT/$1.log")"
    fi
  fi
}
for nu in 0.0 0.1 0.2 0.3 0.4 0.45; do one "vd_tet_$nu" vd "$nu" 0.25 tet; done
# the per-particle-cell volumetric strain (the remedy for locking near 0.5)
# has a much wider stencil; only in the full suite, with a time limit
if [ "${STUDY_QUICK:-0}" -eq 0 ]; then
  one vd_cell_0.45 vd 0.45 0.25 cell 180
fi
for a in 1.0 0.6 0.3 0.15 0.05; do one "classical_$a" classical 0.2 "$a" tet; done
"$PYTHON_VTK" "$STUDY_SRC/analyse.py" "$STUDY_OUT" "$STUDY_FIGDIR" "$STUDY"
