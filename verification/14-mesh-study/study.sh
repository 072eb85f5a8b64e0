#!/bin/sh
# Study 14 driver: the notched prism with the epoxy values for three
# particle sizes and three seeds each, under indirect control on the
# crack-mouth opening; analyse.py reports the dissipated energy per
# ligament area against the band of docs/formulation.md.
set -u
: > "$STUDY_OUT/runs.txt"
one() { # NAME DMIN DMAX SEED
  sed -e "s|@DMIN@|$2|; s|@DMAX@|$3|; s|@SEED@|$4|" \
      -e "s|@OUT@|$STUDY_OUT/runs|; s|@NAME@|$1|" \
      "$STUDY_SRC/specimen.cfg.in" > "$STUDY_OUT/$1.cfg"
  t0=$(date +%s)
  rc=0
  timeout "${LDPMP_STUDY14_TIMEOUT:-900}" "$LDPMP" run --no-plot --overwrite "$STUDY_OUT/$1.cfg" > "$STUDY_OUT/$1.log" 2>&1 || rc=$?
  t1=$(date +%s)
  echo "$1 $3 $4 $rc $((t1 - t0))" >> "$STUDY_OUT/runs.txt"
  [ $rc -eq 0 ] || echo "NOTE|run $1 ended with exit $rc after $((t1 - t0)) s: $(grep 'error' "$STUDY_OUT/$1.log" | tail -n 1)"
}
# the three seeds of a size side by side (one thread each; the runs are
# independent): LDPMP_STUDY14_JOBS=1 runs them one after the other
jobs=${LDPMP_STUDY14_JOBS:-3}
OMP_NUM_THREADS=1; export OMP_NUM_THREADS
for size in "d24 1.2e-3 2.4e-3" "d20 1.0e-3 2.0e-3" "d16 0.8e-3 1.6e-3"; do
  set -- $size
  for seed in 1 2 3; do
    if [ "$jobs" -gt 1 ]; then
      one ${1}_s$seed $2 $3 $seed &
    else
      one ${1}_s$seed $2 $3 $seed
    fi
  done
  wait
done
sort -o "$STUDY_OUT/runs.txt" "$STUDY_OUT/runs.txt"
"$PYTHON_VTK" "$STUDY_SRC/analyse.py" "$STUDY_OUT" "$STUDY_FIGDIR" "$STUDY"
