#!/bin/sh
# One name per concept across commands, old names accepted with a
# deprecation warning for one release: output.directory (ldpmp mesh; was
# output.dir, as in ldpmp run), solver.facet_rtol/facet_atol (ldpmp facet;
# were solver.rtol/atol, which in ldpmp run is the Newton tolerance), and
# solver.overstress_time settable from ldpmp run. Giving a key under both
# names is an input error (exit 2). Prints TAP.
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
: "${LDPMP:?LDPMP must point to the ldpmp binary}"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-names.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT

# ldpmp mesh: output.directory, output.dir deprecated
geo='specimen = { shape = "box"; size = [0.01, 0.01, 0.01]; };
particles = { d_min = 2.0e-3; d_max = 3.0e-3; volume_fraction = 0.2; seed = 3; allow_shortfall = true; };'
printf '%s\noutput = { directory = "%s/new"; plot = false; };\n' "$geo" "$w" > "$w/m1.cfg"
"$LDPMP" -q mesh "$w/m1.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 0 ] && [ -d "$w/new/m1" ] && ! grep -q deprecated "$w/err"
ok $? "mesh: output.directory used, no warning"
printf '%s\noutput = { dir = "%s/old"; plot = false; };\n' "$geo" "$w" > "$w/m2.cfg"
"$LDPMP" mesh "$w/m2.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 0 ] && [ -d "$w/old/m2" ] && grep -q "m2.cfg:[0-9]*: output.dir is deprecated, use output.directory" "$w/err"
ok $? "mesh: output.dir still accepted, with a deprecation warning ($(grep deprecated "$w/err" | head -c 120))"
printf '%s\noutput = { dir = "a"; directory = "b"; plot = false; };\n' "$geo" > "$w/m3.cfg"
"$LDPMP" -q mesh "$w/m3.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "m3.cfg:[0-9]*: output.dir" "$w/err"
ok $? "mesh: both names: exit 2 naming output.dir"

# ldpmp facet: solver.facet_rtol, solver.rtol deprecated
mat='material = { E = 3e9; nu = 0.35; leonov = { chain = ( { E = 0.5e9; theta = 1.0; } ); }; };
history = ( { duration = 1.0; steps = 10; eps_N = 1e-3; } );'
printf '%s\nsolver = { facet_integrator = "cvode"; facet_rtol = 1e-8; };\n' "$mat" > "$w/f1.cfg"
"$LDPMP" facet -q -o "$w/f1.csv" "$w/f1.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 0 ] && ! grep -q deprecated "$w/err"; ok $? "facet: solver.facet_rtol, no warning"
printf '%s\nsolver = { facet_integrator = "cvode"; rtol = 1e-8; };\n' "$mat" > "$w/f2.cfg"
"$LDPMP" facet -o "$w/f2.csv" "$w/f2.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 0 ] && grep -q "f2.cfg:[0-9]*: solver.rtol is deprecated, use solver.facet_rtol" "$w/err" &&
  cmp -s "$w/f1.csv" "$w/f2.csv"
ok $? "facet: solver.rtol still accepted with a warning, same result as facet_rtol"
printf '%s\nsolver = { rtol = 1e-8; facet_rtol = 1e-7; };\n' "$mat" > "$w/f3.cfg"
"$LDPMP" facet -q -o "$w/f3.csv" "$w/f3.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "f3.cfg:[0-9]*: solver.rtol" "$w/err" && [ ! -e "$w/f3.csv" ]
ok $? "facet: both names: exit 2 naming solver.rtol, no output"

# ldpmp run: solver.overstress_time is a key of the run schema
"$LDPMP" run --help-input | grep -q "solver.overstress_time"
ok $? "run: solver.overstress_time is an input key"

echo "1..$n"
[ $failed -eq 0 ]
