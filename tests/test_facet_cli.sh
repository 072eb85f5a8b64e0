#!/bin/sh
# ldpmp facet: input errors give exit 2 with the key path before any output;
# the examples run; a failed step is exit 1 with its context. Prints TAP.
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
: "${LDPMP:?LDPMP must point to the ldpmp binary}"
: "${top_srcdir:=$(cd "$(dirname "$0")/.." && pwd)}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/facet_cli.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT

good_material='E = 3e9; nu = 0.35;
  fracture = { f_t = 60e6; f_s = 90e6; G_ft = 200.0; G_fs = 1000.0; mu0 = 0.2; };
  compaction = { f_Nc0 = 150e6; H_c0 = 3e8; eps_Ncf = 0.2; };'
good_history='history = ( { duration = 1.0; steps = 10; eps_N = 1e-3; } );'

# bad MATERIAL_TEXT HISTORY_TEXT KEY_PATH DESCRIPTION
bad() {
  cat > "$tmp/in.cfg" <<EOC
material = { $1 };
$2
EOC
  rm -f "$tmp/out.csv"
  "$LDPMP" facet -o "$tmp/out.csv" "$tmp/in.cfg" >/dev/null 2>"$tmp/err"; rc=$?
  [ $rc -eq 2 ] && grep -q "in.cfg:[0-9]*: $3" "$tmp/err" && [ ! -e "$tmp/out.csv" ]
  ok $? "$4: exit 2, message names $3, no output ($(head -c 160 "$tmp/err" | tr '\n' ' '))"
}

bad 'E = 3e9; nu = 0.5;' "$good_history" 'material.nu' 'nu = 0.5'
bad 'E = -3e9; nu = 0.3;' "$good_history" 'material.E' 'negative E'
bad 'E = 3e9; nu = 0.35; fracture = { f_t = 60e6; f_s = 20e6; G_ft = 200.0; G_fs = 1000.0; mu0 = 0.2; friction = "linear"; };' \
    "$good_history" 'material.fracture.f_s' 'f_s < 2 mu0 f_t'
bad 'E = 3e9; nu = 0.35; fracture = { f_s = 90e6; G_ft = 200.0; G_fs = 1000.0; mu0 = 0.2; friction = "linear"; };' \
    "$good_history" 'material.fracture.f_t' 'missing f_t'
bad 'E = 3e9; nu = 0.35; fracture = { f_t = 60e6; f_s = 90e6; G_ft = 0.0; G_fs = 1000.0; mu0 = 0.2; friction = "linear"; };' \
    "$good_history" 'material.fracture.G_ft' 'zero G_ft'
bad 'E = 3e9; nu = 0.35; fracture = { f_t = 60e6; f_s = 90e6; G_ft = 200.0; G_fs = 1000.0; mu0 = 0.2; };' \
    "$good_history" 'material.compaction.f_Nc0' 'exponential friction without f_Nc0'
bad 'E = 3e9; nu = 0.35; leonov = { chain = ( { E = 1e9; theta = 1.0; }, { E = 1e9; theta = 0.0; } ); };' \
    "$good_history" 'material.leonov.chain.\[1\].theta' 'zero relaxation time'
bad 'E = 3e9; nu = 0.35; leonov = { chain = ( { E = 2e9; theta = 1.0; }, { E = 1e9; theta = 5.0; } ); };' \
    "$good_history" 'material.leonov.chain' 'chain moduli above E_D'
bad 'E = 3e9; nu = 0.35; leonov = { chain = ( { E = 1e9; theta = 1.0; } ); E_long = 1e9; };' \
    "$good_history" 'material.leonov.E_long' 'chain + E_long != E_D'
bad 'E = 3e9; nu = 0.35; leonov = { sigma_D0 = 2e6; activation_volume = 2e-27; };' \
    "$good_history" 'material.leonov.sigma_D0' 'sigma_D0 and activation volume'
bad 'E = 3e9; nu = 0.35; compaction = { f_Nc0 = 150e6; H_c0 = 3e8; eps_Ncf = 0.01; };' \
    "$good_history" 'material.compaction.eps_Ncf' 'eps_Ncf below eps_Nc0'
bad 'E = 3e9; nu = 0.35; alpha = 0.3;' "$good_history" 'material.alpha' 'alpha in the vd split'
bad 'E = 3e9; nu = 0.35; frcture = { };' "$good_history" 'material.frcture' 'misspelt key'
bad "$good_material" 'history = ( { duration = 1.0; eps_M = 1e-3; sig_M = 1e6; } );' \
    'history.\[0\].sig_M' 'strain and stress control of one component'
bad "$good_material" 'history = ( { duration = -1.0; eps_M = 1e-3; } );' \
    'history.\[0\].duration' 'negative duration'
bad "$good_material" 'history = ( );' 'history' 'empty history'
bad "$good_material snapback = \"never\";" "$good_history" 'material.snapback' 'unknown snap-back policy'
# default facet length 1 mm > 0.9 l_ch = 0.111 mm: refused before any output
bad "$good_material snapback = \"refuse\";" "$good_history" 'material.snapback' 'refuse a facet longer than 0.9 l_ch'

# command-line overrides are checked too
printf 'material = { %s };\n%s\n' "$good_material" "$good_history" > "$tmp/good.cfg"
"$LDPMP" facet --integrator rk4 -o "$tmp/x.csv" "$tmp/good.cfg" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "integrator" "$tmp/err" && [ ! -e "$tmp/x.csv" ]; ok $? "--integrator rk4: exit 2"
"$LDPMP" facet --dt -1 -o "$tmp/x.csv" "$tmp/good.cfg" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && [ ! -e "$tmp/x.csv" ]; ok $? "--dt -1: exit 2"
"$LDPMP" facet "$tmp/good.cfg" "$tmp/good.cfg" >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ]; ok $? "two input files: exit 2"

# a good run: CSV header and one row per step
"$LDPMP" facet -q --integrator cvode --rtol 1e-8 -o "$tmp/good.csv" "$tmp/good.cfg"; rc=$?
[ $rc -eq 0 ] && head -1 "$tmp/good.csv" | grep -q '^t,eps_V,eps_N,eps_M,eps_L,sig_N,sig_M,sig_L,' &&
  [ "$(wc -l < "$tmp/good.csv")" -eq 12 ]
ok $? "good input: exit 0, CSV header t,eps_V,eps_N,eps_M,eps_L,sig_N,sig_M,sig_L,... and 11 rows"
"$LDPMP" facet "$tmp/good.cfg" -o "$tmp/good2.csv" 2>"$tmp/err" >/dev/null; rc=$?
[ $rc -eq 0 ] && grep -q "RHS evals" "$tmp/err" && grep -q "failures" "$tmp/err"; ok $? "prints integrator statistics"

# the default policy (warn) regularises and says so; off warns that it does not
printf 'material = { %s };\n%s\n' "$good_material" "$good_history" > "$tmp/long.cfg"
"$LDPMP" facet -o "$tmp/long.csv" "$tmp/long.cfg" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && grep -q 'snap-back: 1 of 1 facets.*strength is reduced to 0.333' "$tmp/err"
ok $? "1 mm facet, snapback = warn: exit 0, strength factor sqrt(0.9 l_ch/l) = 0.333 reported"
printf 'material = { %s snapback = "off"; };\n%s\n' "$good_material" "$good_history" > "$tmp/off.cfg"
"$LDPMP" facet -o "$tmp/off.csv" "$tmp/off.cfg" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && grep -q 'snap-back: .*"off", snap back' "$tmp/err"; ok $? "snapback = off: exit 0 with a warning"

# a stress target above the strength: run failure (exit 1) with context
printf 'material = { %s };\nhistory = ( { duration = 1.0; steps = 10; sig_N = 90e6; } );\n' "$good_material" > "$tmp/over.cfg"
"$LDPMP" facet -o "$tmp/over.csv" "$tmp/over.cfg" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q 'history.\[0\] step' "$tmp/err"; ok $? "stress beyond the strength: exit 1 naming the step ($(tail -c 200 "$tmp/err" | tr '\n' ' '))"


# The CSV replaces the previous one only when complete: kill -9 in the middle
# of a long run leaves the previous CSV byte for byte; the next run removes
# the dead run's temporary; a failed run keeps its rows in CSV.partial.
printf 'material = { %s };\nhistory = ( { duration = 1.0; steps = 50000000; eps_N = 1e-4; } );\n' "$good_material" > "$tmp/long.cfg"
cp "$tmp/good.csv" "$tmp/keep.csv"
"$LDPMP" facet -q -o "$tmp/keep.csv" "$tmp/long.cfg" & pid=$!
k=0; while [ $k -lt 200 ] && ! ls "$tmp"/keep.csv.tmp.* >/dev/null 2>&1; do sleep 0.05; k=$((k+1)); done
sleep 0.2; kill -9 $pid; wait $pid 2>/dev/null
cmp -s "$tmp/good.csv" "$tmp/keep.csv" && ls "$tmp"/keep.csv.tmp.$pid >/dev/null 2>&1
ok $? "ldpmp facet killed mid-run: the previous CSV is intact, the partial one in keep.csv.tmp.$pid"
"$LDPMP" facet -o "$tmp/keep.csv" "$tmp/good.cfg" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && ! ls "$tmp"/keep.csv.tmp.* >/dev/null 2>&1 && grep -q "removed .*keep.csv.tmp.$pid" "$tmp/err"
ok $? "the next run removes the stale temporary of the killed run"
cp "$tmp/good.csv" "$tmp/over.csv"
"$LDPMP" facet -o "$tmp/over.csv" "$tmp/over.cfg" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && cmp -s "$tmp/good.csv" "$tmp/over.csv" && [ "$(wc -l < "$tmp/over.csv.partial")" -gt 1 ] && ! ls "$tmp"/over.csv.tmp.* >/dev/null 2>&1
ok $? "a failed run leaves the previous CSV and its rows in over.csv.partial"

"$LDPMP" facet --help-input | grep -q 'material.fracture.f_s'; ok $? "--help-input lists material.fracture.f_s"
"$LDPMP" facet --help | grep -q 'Usage: ldpmp facet'; ok $? "--help"

for ex in relaxation creep tension-softening shear-compression; do
  "$LDPMP" facet -q -o "$tmp/$ex.csv" "$top_srcdir/examples/facet/$ex.cfg"; rc=$?
  [ $rc -eq 0 ] && [ "$(wc -l < "$tmp/$ex.csv")" -gt 100 ]; ok $? "example $ex runs"
done

# plausibility: far-off parameters warn (naming key, value and range) and run
warn() {
  printf 'material = { %s };\n%s\n' "$1" "$good_history" > "$tmp/warn.cfg"
  "$LDPMP" facet -o "$tmp/warn.csv" "$tmp/warn.cfg" >/dev/null 2>"$tmp/err"; rc=$?
  [ $rc -eq 0 ] && grep -q "warn.cfg:[0-9]*: $2 = .* lies far outside .*plausible $3" "$tmp/err" &&
    { [ -z "$4" ] || grep -q "$4" "$tmp/err"; }
  ok $? "$5: warning names $2 and the range $3, exit 0 ($(grep warning "$tmp/err" | head -n 1 | head -c 200))"
}
warn 'E = 3000; nu = 0.35;' 'material.E' '1e+08 to 2e+11 Pa' 'meant in MPa' 'E = 3000 (MPa slip)'
warn 'E = 1e-300; nu = 0.35;' 'material.E' '1e+08 to 2e+11 Pa' '' 'E = 1e-300'
warn 'E = 3e9; nu = 0.35; fracture = { f_t = 60; f_s = 90e6; G_ft = 200.0; G_fs = 1000.0; mu0 = 0.2; friction = "linear"; };' \
     'material.fracture.f_t' '100000 to 3e+08 Pa' 'meant in MPa' 'f_t = 60 (MPa slip)'
warn 'E = 3e9; nu = 0.35; leonov = { sigma_D0 = 2e6; temperature = 23.0; };' \
     'material.leonov.temperature' '150 to 700 K' 'Celsius' 'temperature 23 K'
warn 'E = 3e9; nu = 0.35; leonov = { chain = ( { E = 1e-9; theta = 1.0; } ); };' \
     'material.leonov.chain.\[0\].E' '1000 to 2e+11 Pa' '' 'chain modulus 1e-9 Pa'
printf 'material = { %s };\n%s\n' "$good_material" "$good_history" > "$tmp/plain.cfg"
"$LDPMP" facet -o "$tmp/plain.csv" "$tmp/plain.cfg" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && ! grep -q "lies far outside" "$tmp/err"; ok $? "typical epoxy parameters: no plausibility warning"
for ex in relaxation creep tension-softening shear-compression; do
  "$LDPMP" facet -o "$tmp/$ex-w.csv" "$top_srcdir/examples/facet/$ex.cfg" >/dev/null 2>"$tmp/err"
  ! grep -q "lies far outside" "$tmp/err"; ok $? "example $ex: no plausibility warning"
done

echo "1..$n"
[ $failed -eq 0 ]
