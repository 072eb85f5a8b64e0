#!/bin/sh
# ldpmp run with an `environment` group: input errors (exit 2, FILE:LINE:
# environment.KEY, nothing written), and a creep run at 318 K with an
# Arrhenius shift that reproduces the 296 K run on a time grid scaled by a_T
# (time-temperature superposition through the whole program).
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
: "${LDPMP:=./ldpmp}"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-env.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT

# $1 name, $2 hold duration (s), $3 ramp duration (s), $4 environment group
cfg() {
cat <<CFG
specimen = { shape = "box"; size = [0.008, 0.008, 0.0096]; };
particles = { d_min = 2.0e-3; d_max = 3.0e-3; volume_fraction = 0.25; seed = 5; allow_shortfall = true; };
material = {
  E = 3.0e9; nu = 0.3;
  leonov = { chain = ( { E = 0.5e9; theta = 10.0; }, { E = 0.4e9; theta = 1.0e3; } ); };
};
$4
boundary = { platens = ( { name = "bottom"; face = "z-"; }, { name = "top"; face = "z+"; } ); };
loading = {
  segments = ( { duration = $3; steps = 2; }, { duration = $2; steps = 12; growth = 1.6; } );
  channels = ( { platen = "top"; component = "uz"; control = "force"; values = [ -200.0, -200.0 ]; } );
};
solver = { rtol = 1e-10; threads = 1; };
output = { name = "$1"; directory = "$w/out"; vtk_every = 0; checkpoint_every = 0; plot = false; };
CFG
}

cfg bad 1e4 0.1 'environment = { shift = "wlf"; reference_temperature = 296.0; wlf_c2 = 51.6;
  temperature = { times = [ 0.0, 10.0 ]; values = [ 296.0, 240.0 ]; }; };' > "$w/bad.cfg"
"$LDPMP" run "$w/bad.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "bad.cfg:[0-9]*: environment.temperature.values" "$w/err" && [ ! -e "$w/out" ]
ok $? "WLF history below T_ref - C2: exit 2, FILE:LINE: environment.temperature.values ($(head -c 200 "$w/err"))"

cfg bad2 1e4 0.1 'environment = { temperature = { times = [ 0.0, 10.0 ]; values = [ 296.0 ]; }; };' > "$w/bad2.cfg"
"$LDPMP" run "$w/bad2.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "environment.temperature.values: expected one value per time" "$w/err" && [ ! -e "$w/out" ]
ok $? "history with fewer values than times: exit 2"

# a_T(318 K) for E_a = 90 kJ/mol, T_ref = 296 K: exp(9e4/8.314462618 (1/318 - 1/296))
aT=0.0796628938
cfg ref 1e4 0.1 '' > "$w/ref.cfg"
"$LDPMP" -q run "$w/ref.cfg" 2>"$w/err"; rc1=$?
hold=$(awk -v a=$aT 'BEGIN { printf "%.17g", 1e4 * a }')
ramp=$(awk -v a=$aT 'BEGIN { printf "%.17g", 0.1 * a }')
cfg hot "$hold" "$ramp" 'environment = { shift = "arrhenius"; activation_energy = 9.0e4;
  reference_temperature = 296.0; temperature = { times = [ 0.0 ]; values = [ 318.0 ]; }; };' > "$w/hot.cfg"
"$LDPMP" -q run "$w/hot.cfg" 2>>"$w/err"; rc2=$?
[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ]
ok $? "reference and 318 K runs exit 0 $(head -c 200 "$w/err")"
# column 3: platen displacement; relative difference at every step (the
# a_T written here has 9 digits: the grids agree to 1e-9 relative, so the
# creep displacements to about that)
paste -d, "$w/out/ref/run.csv" "$w/out/hot/run.csv" | awk -F, -v nc=$(head -1 "$w/out/ref/run.csv" | awk -F, '{print NF}') '
  NR > 1 { a = $3; b = $(nc + 3); d = a - b; if (d < 0) d = -d; if (d > m) m = d; last = a }
  END { if (last < 0) last = -last; printf "# max |u_hot - u_ref| = %.3g of %.3g m\n", m, last; exit !(m < 1e-7 * last) }'
ok $? "318 K creep on the grid t a_T matches the 296 K creep on t"
# without the shift the 318 K grid gives a different (slower) curve
cfg cold "$hold" "$ramp" '' > "$w/cold.cfg"
"$LDPMP" -q run "$w/cold.cfg" 2>>"$w/err"
paste -d, "$w/out/ref/run.csv" "$w/out/cold/run.csv" | awk -F, -v nc=$(head -1 "$w/out/ref/run.csv" | awk -F, '{print NF}') '
  NR > 1 { a = $3; b = $(nc + 3); d = a - b; if (d < 0) d = -d; if (d > m) m = d; last = a }
  END { if (last < 0) last = -last; exit !(m > 1e-2 * last) }'
ok $? "control: without the environment the scaled grid does not match"

echo "1..$n"
[ $failed -eq 0 ]
