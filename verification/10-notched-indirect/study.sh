#!/bin/sh
# Study 10 driver: the notched prism traced under indirect control (the
# crack-mouth opening as the measure) to a CMOD of 0.3 mm, then under
# displacement control of the right platen to the platen displacement the
# indirect run ended at, and once more under the dissipation-based
# arc-length control; analyse.py compares the curves and energies.
set -u
one() { # NAME LOADING
  sed -e "s|@LOADING@|$2|; s|@OUT@|$STUDY_OUT/runs|; s|@NAME@|$1|" \
      "$STUDY_SRC/specimen.cfg.in" > "$STUDY_OUT/$1.cfg"
  t0=$(date +%s)
  rc=0
  timeout 600 "$LDPMP" run --no-plot "$STUDY_OUT/$1.cfg" > "$STUDY_OUT/$1.log" 2>&1 || rc=$?
  t1=$(date +%s)
  echo "$1 $rc $((t1 - t0))" >> "$STUDY_OUT/runs.txt"
  [ $rc -eq 0 ] || echo "NOTE|run $1 ended with exit $rc after $((t1 - t0)) s: $(grep 'error' "$STUDY_OUT/$1.log" | tail -n 1)"
}
: > "$STUDY_OUT/runs.txt"
# notch mouth: the notch spans x = 5.5 .. 6.5 mm at y = 0
CMOD='measure = { a = { nearest = [0.0055, 0.0, 0.003]; }; b = { nearest = [0.0065, 0.0, 0.003]; }; component = "ux"; };'
one indirect "segments = ( { duration = 1.0; } ); channels = ( { platen = \"right\"; component = \"ux\"; values = [ 1.0e-3 ]; } ); indirect = { $CMOD target = 3.0e-4; increment = 2.0e-6; max_increment = 2.0e-6; };"
U_end=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "right_ux_disp_m") c = i; next } { u = $c } END { printf "%.12e", u }' "$STUDY_OUT/runs/indirect/run.csv" 2>/dev/null)
[ -n "$U_end" ] || U_end=1.0e-4
# the same with the dissipation-based arc-length control taking over from
# the CMOD after 5 mJ of dissipation: 1 mJ per step (0.05-2 mJ); the CMOD
# lands the run on its target
one arc "segments = ( { duration = 1.0; } ); channels = ( { platen = \"right\"; component = \"ux\"; values = [ 1.0e-3 ]; } ); indirect = { $CMOD target = 3.0e-4; increment = 2.0e-6; max_increment = 2.0e-6; arc = { dissipation = 1.0e-3; min_dissipation = 5.0e-5; max_dissipation = 2.0e-3; switch_dissipation = 5.0e-3; }; };"
one displacement "segments = ( { duration = 1.0; steps = 150; } ); channels = ( { platen = \"right\"; component = \"ux\"; values = [ $U_end ]; } );"
"$PYTHON_VTK" "$STUDY_SRC/analyse.py" "$STUDY_OUT" "$STUDY_FIGDIR" "$STUDY"
