#!/bin/sh
# Study 06 driver: tension to separation of three geometrically similar
# cubes, the 6 mm cube also with 2x and 4x the steps (full suite only), then
# analyse.py (energy per ligament area, step refinement, curves, CHECK lines).
set -u
runs=$STUDY_OUT/runs.txt
: > "$runs"
one() { # one NAME L DMIN DMAX U1 U2 N1 N2 TIMEOUT
  sed -e "s|@L@|$2|g; s|@DMIN@|$3|; s|@DMAX@|$4|; s|@U1@|$5|; s|@U2@|$6|" \
      -e "s|@N1@|$7|; s|@N2@|$8|" \
      -e "s|@OUT@|$STUDY_OUT/runs|; s|@NAME@|$1|" \
      "$STUDY_SRC/prism.cfg.in" > "$STUDY_OUT/$1.cfg"
  t0=$(date +%s)
  rc=0
  timeout "$9" "$LDPMP" run --no-plot --overwrite "$STUDY_OUT/$1.cfg" > "$STUDY_OUT/$1.log" 2>&1 || rc=$?
  t1=$(date +%s)
  # runs.txt: name L exit seconds steps-factor (1: the size series)
  echo "$1 $2 $rc $((t1 - t0)) $(($7 / 12))" >> "$runs"
  if [ $rc -eq 124 ]; then
    echo "NOTE|run $1 (L = $2 m) stopped at the $9 s time limit"
  elif [ $rc -ne 0 ]; then
    echo "NOTE|run $1 (L = $2 m) ended with exit $rc after $((t1 - t0)) s: $(grep 'error' "$STUDY_OUT/$1.log" | tail -n 1)"
  fi
}
# displacements: about 3x the peak displacement at the end of segment 1,
# then to 1.0 mm, 13 w_ft (w_ft = 75 um, w_fs = 190 um); 12 + 96 steps
# (the first version stopped at 0.5 mm, where 8 % of the peak force is
# still left in every cube: the force falls below 5 % at about 0.58 mm)
one L06 0.006 0.75e-3 1.5e-3 3.6e-5 1.0e-3 12 96 240
one L09 0.009 1.125e-3 2.25e-3 5.4e-5 1.0e-3 12 96 240
if [ "${STUDY_QUICK:-0}" -eq 0 ]; then
  one L13 0.0135 1.6875e-3 3.375e-3 8.1e-5 1.0e-3 12 96 240
  # step refinement of the 6 mm cube: the same run with 2x (the check) and
  # 4x (observed order, a note) the steps in both segments
  one L06_2N 0.006 0.75e-3 1.5e-3 3.6e-5 1.0e-3 24 192 240
  one L06_4N 0.006 0.75e-3 1.5e-3 3.6e-5 1.0e-3 48 384 240
fi
"$PYTHON_VTK" "$STUDY_SRC/analyse.py" "$STUDY_OUT" "$STUDY_FIGDIR" "$STUDY"
