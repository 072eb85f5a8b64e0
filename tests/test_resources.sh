#!/bin/sh
# ldpmp mesh / run: resources before work. A mesostructure whose estimated
# memory exceeds the limit (the available memory, or ldpmp --max-memory) is
# refused with exit 2 at once, naming particles.d_min; the estimate is
# printed with -v; a volume fraction the placement cannot reach is exit 2
# with the fraction reached. Prints TAP.
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
: "${LDPMP:=./ldpmp}"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-res.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT

# $1 d_min, $2 box edge, $3 allow_shortfall, $4 volume fraction
cfg() {
cat <<CFG
specimen = { shape = "box"; size = [$2, $2, $2]; };
particles = { d_min = $1; d_max = 3.0e-3; volume_fraction = $4; seed = 5;
  allow_shortfall = $3; };
material = { E = 3.0e9; nu = 0.3; };
boundary = { platens = ( { name = "bottom"; face = "z-"; }, { name = "top"; face = "z+"; } ); };
loading = { segments = ( { duration = 1.0; steps = 2; } );
  channels = ( { platen = "top"; component = "uz"; control = "displacement"; values = [ 1.0e-6 ]; } ); };
output = { name = "r"; directory = "$w/out"; plot = false; };
CFG
}

# d_min = 1e-9 m: 1e17 particles; refused before any allocation (the
# timeout only catches a hang: the old reader allocated ~110 MB/s forever)
cfg 1e-9 0.010 true 0.25 > "$w/tiny.cfg"
timeout 60 "$LDPMP" run "$w/tiny.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "tiny.cfg:2: particles.d_min: .*e+1[0-9] particles.*more than the limit" "$w/err" && [ ! -e "$w/out" ]
ok $? "run with d_min = 1e-9: exit 2 at once, naming particles.d_min ($(head -c 240 "$w/err"))"

# a 1 km cube for ldpmp mesh
cat > "$w/km.cfg" <<CFG
specimen = { shape = "box"; size = [1000.0, 1000.0, 1000.0]; };
particles = { d_min = 2.0e-3; d_max = 3.0e-3; volume_fraction = 0.25; };
output = { dir = "$w/out"; };
CFG
timeout 60 "$LDPMP" mesh "$w/km.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "km.cfg:[0-9]*: particles.d_min: .*memory" "$w/err" && [ ! -e "$w/out" ]
ok $? "mesh of a 1 km cube: exit 2 at once ($(head -c 200 "$w/err"))"

# --max-memory below a small run's estimate refuses it; -v prints the
# estimate; 'none' lifts the limit
cfg 2.0e-3 0.010 true 0.25 > "$w/small.cfg"
"$LDPMP" --max-memory 1M run "$w/small.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "particles.d_min: .*limit of 1 MiB (--max-memory)" "$w/err" && [ ! -e "$w/out" ]
ok $? "--max-memory 1M refuses a small run ($(head -c 200 "$w/err"))"
"$LDPMP" -v --max-memory none run "$w/small.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 0 ] && grep -q "resources (estimate): .* particles, .* facets, .* unknowns; memory about" "$w/err"
ok $? "-v prints the estimate; --max-memory none runs ($(grep resources "$w/err" | head -c 200))"
"$LDPMP" --max-memory 12X run "$w/small.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--max-memory: expected a size" "$w/err"
ok $? "a bad --max-memory is a usage error"

# a volume fraction the placement cannot reach: input problem, exit 2
cfg 2.0e-3 0.010 false 0.6 > "$w/dense.cfg"
rm -rf "$w/out"
"$LDPMP" run "$w/dense.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "dense.cfg:2: particles.volume_fraction: .*achieved volume fraction 0\.[0-9]* of target 0.6000. Lower particles.volume_fraction" "$w/err" && [ ! -e "$w/out" ]
ok $? "unreachable volume fraction: exit 2 with the fraction reached ($(head -c 240 "$w/err"))"

echo "1..$n"
[ $failed -eq 0 ]
