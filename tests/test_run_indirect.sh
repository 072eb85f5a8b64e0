#!/bin/sh
# ldpmp run with loading.indirect on a small prism: input errors (exit 2,
# nothing written), a run to the target measure with the scheme's columns in
# run.csv and the energy balance closed, the dissipated energy per ligament
# area in run.json, and a restart from a checkpoint reproducing the
# uninterrupted run bit for bit; the run and the restart again with the
# sourced epoxy values, where the snap-back rule acts on every facet; its progress lines.
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
: "${LDPMP:=./ldpmp}"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-ind.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT

# $1 name, $2 directory, $3 segments, $4 indirect group body
cfg() {
cat <<CFG
specimen = { shape = "box"; size = [0.010, 0.010, 0.012]; };
particles = { d_min = 2.0e-3; d_max = 3.0e-3; volume_fraction = 0.25; seed = 5; allow_shortfall = true; };
material = {
  E = 3.0e9; nu = 0.3;
  leonov = { chain = ( { E = 0.5e9; theta = 2.0; } ); };
  fracture = { f_t = 20.0e6; f_s = 40.0e6; G_ft = 1500.0; G_fs = 7500.0; mu0 = 0.2; friction = "linear"; };
};
boundary = { platens = ( { name = "bottom"; face = "z-"; }, { name = "top"; face = "z+"; } ); };
loading = {
  segments = ( $3 );
  channels = ( { platen = "top"; component = "uz"; values = [ 1.0e-4 ]; } );
  indirect = { $4 };
};
solver = { rtol = 1e-6; };
output = { name = "$1"; directory = "$2"; vtk_every = 0; checkpoint_every = 1; plot = false; };
CFG
}
SEG='{ duration = 2.0; }'
IND='measure = { a = { face = "z-"; }; b = { face = "z+"; }; component = "uz"; };
  target = 1.2e-4; increment = 1.0e-5; max_increment = 2.0e-5;'

# 1. input errors
cfg e1 "$w/out_e" '{ duration = 1.0; }, { duration = 1.0; }' "$IND" > "$w/e1.cfg"
"$LDPMP" -q run "$w/e1.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "e1.cfg:[0-9]*: loading.segments: expected one segment" "$w/err" && [ ! -e "$w/out_e" ]
ok $? "two segments with loading.indirect: exit 2, nothing written ($(head -c 200 "$w/err"))"
cfg e2 "$w/out_e" "$SEG" 'measure = { b = { face = "z+"; }; component = "uz"; };
  target = 1.0e-4; increment = 2.0e-5; max_increment = 1.0e-5;' > "$w/e2.cfg"
"$LDPMP" -q run "$w/e2.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "loading.indirect.max_increment: expected 0 or at least increment" "$w/err"
ok $? "max_increment < increment: exit 2 ($(head -c 200 "$w/err"))"
cfg e3 "$w/out_e" "$SEG" 'measure = { b = { tolerance = 1e-6; }; component = "uz"; };
  target = 1.0e-4; increment = 1.0e-5;' > "$w/e3.cfg"
"$LDPMP" -q run "$w/e3.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "loading.indirect.measure.b: expected .face. or .nearest." "$w/err"
ok $? "a measure set without a selector: exit 2 ($(head -c 200 "$w/err"))"
cfg e4 "$w/out_e" "$SEG" 'measure = { b = { face = "z+"; band_axis = "x"; band_center = 0.5; band_width = 1e-4; }; component = "uz"; };
  target = 1.0e-4; increment = 1.0e-5;' > "$w/e4.cfg"
"$LDPMP" -q run "$w/e4.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "loading.indirect.measure.b.face: selects no node" "$w/err"
ok $? "a measure set that selects no node: exit 2 ($(head -c 200 "$w/err"))"

cfg e5 "$w/out_e" "$SEG" 'measure = { b = { face = "z+"; }; }; increment = 1.0e-5;' > "$w/e5.cfg"
"$LDPMP" -q run "$w/e5.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "e5.cfg:[0-9]*: loading.indirect: missing required key loading.indirect.target" "$w/err"
ok $? "loading.indirect without a target: exit 2 ($(head -c 200 "$w/err"))"
cfg e7 "$w/out_e7" "$SEG" "$IND dissipation_increment = -1.0e-3;" > "$w/e7.cfg"
"$LDPMP" -q run "$w/e7.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "e7.cfg:[0-9]*: loading.indirect.dissipation_increment" "$w/err" && [ ! -e "$w/out_e7" ]
ok $? "a negative dissipation_increment: exit 2, nothing written ($(head -c 200 "$w/err"))"
cfg e8 "$w/out_e8" "$SEG" "$IND arc = { min_dissipation = 1.0e-4; };" > "$w/e8.cfg"
"$LDPMP" -q run "$w/e8.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "e8.cfg:[0-9]*: loading.indirect.arc.dissipation: expected a positive energy" "$w/err" && [ ! -e "$w/out_e8" ]
ok $? "an arc group without its dissipation: exit 2, nothing written ($(head -c 200 "$w/err"))"
cfg e9 "$w/out_e9" "$SEG" "$IND arc = { dissipation = 1.0e-4; min_dissipation = 2.0e-4; };" > "$w/e9.cfg"
"$LDPMP" -q run "$w/e9.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "e9.cfg:[0-9]*: loading.indirect.arc.min_dissipation: expected at most dissipation" "$w/err"
ok $? "arc min_dissipation above dissipation: exit 2 ($(head -c 200 "$w/err"))"
# without loading.indirect the group's keys are not required
cfg e6 "$w/out_e6" "$SEG" 'measure = { b = { face = "z+"; }; }; target = 1.0e-5; increment = 1.0e-5;' | sed '/indirect = /d' > "$w/e6.cfg"
"$LDPMP" -q run --stop-after 1 "$w/e6.cfg" >/dev/null 2>"$w/err"; rc=$?
ok $rc "loading without indirect runs as before ($(head -c 200 "$w/err"))"

# 2. a run to the target
cfg ind "$w/out_a" "$SEG" "$IND" > "$w/a.cfg"
"$LDPMP" -q run "$w/a.cfg" 2>"$w/err"; rc=$?
ok $rc "indirect run exits 0 ($(head -c 200 "$w/err"))"
csv="$w/out_a/ind/run.csv"
head -1 "$csv" | grep -q "load_factor,measure,increment,control,step_dissipation,arc_tau$"
ok $? "run.csv carries load_factor, measure, increment, control, step_dissipation, arc_tau"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  { m = $(c["measure"]); lam = $(c["load_factor"]); u = $(c["top_uz_disp_m"]); e = $(c["energy_error"]);
    if (e < 0) e = -e; if (e > emax) emax = e;
    d = lam * 1.0e-4 - u; if (d < 0) d = -d; if (d > dmax) dmax = d }
  END { if (m - 1.2e-4 > 1e-18 || 1.2e-4 - m > 1e-18) exit 1; if (emax > 1e-9) exit 2; if (dmax > 1e-15) exit 3 }' "$csv"
ok $? "the last measure is the target, |energy_error| <= 1e-9, top displacement = lambda x pattern"

# the dissipated energy per ligament area in run.json: the last row's
# dissipated_J over the 10 x 10 mm cross section, next to the facets' G_ft
dis=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } { d = $(c["dissipated_J"]) } END { printf "%.17g", d }' "$csv")
grep '"result"' "$w/out_a/ind/run.json" | tr -d '{}",' | awk -v d="$dis" '
  { for (i = 1; i < NF; i++) v[$i] = $(i + 1) }
  function rel(x, y) { x = x - y; if (x < 0) x = -x; return x <= 1e-12 * (y < 0 ? -y : y) }
  END { exit !(d > 0 && rel(v["dissipated_J:"], d) && v["ligament_area_m2:"] == 1e-4 &&
               rel(v["dissipated_per_ligament_J_m2:"], d / 1e-4) && v["G_ft_J_m2:"] == 1500) }'
ok $? "run.json result: dissipated $dis J over the 1e-4 m^2 section, per area and G_ft = 1500 J/m^2 beside it"

# 3. restart bit for bit
cfg ind "$w/out_b" "$SEG" "$IND" > "$w/b.cfg"
"$LDPMP" -q run --stop-after 4 "$w/b.cfg" 2>"$w/err" &&
  "$LDPMP" -q run --restart "$w/b.cfg" 2>"$w/err"; rc=$?
ok $rc "--stop-after 4, then --restart to the end ($(head -c 200 "$w/err"))"
cmp -s "$w/out_a/ind/checkpoint.bin" "$w/out_b/ind/checkpoint.bin"
ok $? "final checkpoint identical bit for bit"
# all columns but the timings (facet_seconds, assembly_seconds, step_seconds)
hdr=$(head -1 "$csv" | tr ',' '\n' | grep -n -v -e facet_seconds -e assembly_seconds -e step_seconds | cut -d: -f1 | paste -sd, -)
cut -d, -f"$hdr" "$csv" > "$w/a.csv"; cut -d, -f"$hdr" "$w/out_b/ind/run.csv" > "$w/b.csv"
cmp -s "$w/a.csv" "$w/b.csv"
ok $? "run.csv identical to the uninterrupted run (timings excepted)"

# 4. the same with the sourced epoxy values (docs/parameters.md): the
# snap-back rule regularises every facet; into the damage range (cracking
# from step 9), restart from step 10 bit for bit, energy balance closed;
# the increments driven by the dissipation per step (dissipation_increment)
HON='s/fracture = { f_t = 20.0e6; f_s = 40.0e6; G_ft = 1500.0; G_fs = 7500.0;/fracture = { f_t = 60.0e6; f_s = 120.0e6; G_ft = 200.0; G_fs = 1000.0;/'
INDH='measure = { a = { face = "z-"; }; b = { face = "z+"; }; component = "uz"; };
  target = 6.0e-5; increment = 5.0e-6; max_increment = 5.0e-6;
  dissipation_increment = 2.0e-4;'
cfg hon "$w/out_h" "$SEG" "$INDH" | sed "$HON" > "$w/h.cfg"
cfg hon "$w/out_i" "$SEG" "$INDH" | sed "$HON" > "$w/i.cfg"
"$LDPMP" run "$w/h.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 0 ] && grep -q "snap-back: [0-9]* of [0-9]* facets" "$w/err"
ok $? "sourced values: exit 0, the snap-back rule reported ($(grep snap-back "$w/err" | head -c 200))"
hcsv="$w/out_h/hon/run.csv"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  { e = $(c["energy_error"]); if (e < 0) e = -e; if (e > emax) emax = e; d = $(c["dissipated_J"]) }
  END { exit !(emax <= 1e-9 && d > 1e-4) }' "$hcsv"
ok $? "sourced values: energy balance to 1e-9, dissipation on ($(tail -1 "$hcsv" | cut -d, -f8))"
# the controller: without it this run keeps its 5 um increments to the
# end (no cut, no hard step); with it the increments fall below 4 um as the
# dissipation per step passes 2e-4 J, by at most 1/growth^2 per step (the
# landing on the target aside)
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  { h = $(c["increment"]); m = $(c["measure"]);
    if (n > 0 && h < hprev / 2.25 * 0.999 && m < 6.0e-5 - 1e-12) bad++;
    if (h < 4.0e-6) short++;
    hprev = h; n++ }
  END { exit !(bad == 0 && short > 0) }' "$hcsv"
ok $? "sourced values: dissipation_increment shortens the increments as the dissipation per step grows"
"$LDPMP" -q run --stop-after 10 "$w/i.cfg" 2>"$w/err" &&
  "$LDPMP" -q run --restart "$w/i.cfg" 2>"$w/err"; rc=$?
cmp -s "$w/out_h/hon/checkpoint.bin" "$w/out_i/hon/checkpoint.bin" && [ $rc -eq 0 ]
ok $? "sourced values: restart from step 10, final checkpoint identical bit for bit"
hdr=$(head -1 "$hcsv" | tr ',' '\n' | grep -n -v -e facet_seconds -e assembly_seconds -e step_seconds | cut -d: -f1 | paste -sd, -)
cut -d, -f"$hdr" "$hcsv" > "$w/h.csv"; cut -d, -f"$hdr" "$w/out_i/hon/run.csv" > "$w/i.csv"
cmp -s "$w/h.csv" "$w/i.csv"
ok $? "sourced values: run.csv identical to the uninterrupted run (timings excepted)"

# 5. progress (not quiet, stderr a file: plain lines): the step count is not
# known in advance, so the fraction of the horizon instead of "step N/-1",
# and the Newton iterations within a step
cfg ind "$w/out_c" "$SEG" "$IND" > "$w/c.cfg"
"$LDPMP" run "$w/c.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 0 ] && grep -q "ldpmp: run .*step [0-9]*, [0-9.]* % of the horizon" "$w/err" &&
  ! grep -q "step [0-9]*/-1" "$w/err"
ok $? "progress shows the fraction of the horizon, never step N/-1 ($(grep -m1 'ldpmp: run ' "$w/err" | head -c 200))"
grep -q "ldpmp: run .*iteration [0-9]* ([0-9]* in the step), |R| = .* N, [0-9]* cuts" "$w/err"
ok $? "progress within a step: Newton iteration, residual, cuts"

echo "1..$n"
[ $failed -eq 0 ]
