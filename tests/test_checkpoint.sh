#!/bin/sh
# ldpmp run --restart: a checkpoint that was altered, cut short or written
# for another input is refused (exit 2, the reason named, nothing
# rewritten); output settings may change on restart and the .pvd series
# lists exactly the frames on disk; the frame of a stopped step is listed;
# stale temporaries of killed runs are removed; a full disk (a small tmpfs,
# where mounting one is allowed) leaves run.csv at its last complete row
# and the message names it. Prints TAP.
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
skip() { n=$((n+1)); echo "ok $n # SKIP $1"; }
: "${LDPMP:=./ldpmp}"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-ck.XXXXXX") || exit 1
mnt=""
trap 'if [ -n "$mnt" ]; then umount "$mnt" 2>/dev/null; fi; rm -rf "$w"' EXIT

# $1 name, $2 directory, $3 E, $4 seed, $5 vtk_every, $6 checkpoint_every,
# $7 steps of the second segment
cfg() {
cat <<CFG
specimen = { shape = "box"; size = [0.010, 0.010, 0.012]; };
particles = { d_min = 2.0e-3; d_max = 3.0e-3; volume_fraction = 0.25; seed = $4; allow_shortfall = true; };
material = {
  E = $3; nu = 0.3;
  leonov = { chain = ( { E = 0.5e9; theta = 2.0; } ); };
};
boundary = { platens = ( { name = "bottom"; face = "z-"; }, { name = "top"; face = "z+"; } ); };
loading = {
  segments = ( { duration = 1.0; steps = 6; }, { duration = 1.0; steps = $7; } );
  channels = ( { platen = "top"; component = "uz"; control = "displacement"; values = [ 6.0e-5, 6.0e-5 ]; } );
};
solver = { rtol = 1e-6; };
output = { name = "$1"; directory = "$2"; vtk_every = $5; checkpoint_every = $6; plot = false; };
CFG
}
u64() { od -An -t u8 -j "$2" -N 8 "$1" | tr -d ' '; }
# overwrite byte $2 of file $1 with its complement
flip() {
  b=$(od -An -t u1 -j "$2" -N 1 "$1" | tr -d ' ')
  printf "$(printf '\\%03o' $((255 - b)))" | dd of="$1" bs=1 seek="$2" conv=notrunc 2>/dev/null
}
# run.csv without the timing columns (*_seconds)
untimed() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = $i !~ /_seconds$/ }
           { s = ""; for (i = 1; i <= NF; i++) if (keep[i]) s = s $i ","; print s }' "$1"
}

# the uninterrupted run, and one stopped at step 4 (checkpoint there)
cfg ref "$w/out" 3.0e9 5 2 1 4 > "$w/ref.cfg"
"$LDPMP" -q run "$w/ref.cfg" 2>"$w/err"; ok $? "reference run ($(head -c 120 "$w/err"))"
cfg a "$w/out" 3.0e9 5 2 1 4 > "$w/a.cfg"
"$LDPMP" -q run --stop-after 4 "$w/a.cfg" 2>"$w/err"
d="$w/out/a"
cp "$d/checkpoint.bin" "$w/ck4.bin"; cp "$d/run.csv" "$w/csv4"
idn=$(u64 "$w/ck4.bin" 112)
ss=$(u64 "$w/ck4.bin" 72)
state=$((120 + idn))

# restart from a bad checkpoint: exit 2, message, run.csv untouched
# $1 description, $2 grep pattern
refused() {
  "$LDPMP" -q run --restart "$w/a.cfg" >/dev/null 2>"$w/err"; rc=$?
  [ $rc -eq 2 ] && grep -q "$2" "$w/err" && cmp -s "$d/run.csv" "$w/csv4"
  ok $? "$1: exit 2 ($(head -c 200 "$w/err" | tr '\n' ' '))"
}
cp "$w/ck4.bin" "$d/checkpoint.bin"; flip "$d/checkpoint.bin" 104
refused "step field altered" "checkpoint.bin is corrupted: its checksum"
cp "$w/ck4.bin" "$d/checkpoint.bin"; flip "$d/checkpoint.bin" $((state + 24 + 6))
refused "force scale altered" "checkpoint.bin is corrupted: its checksum"
cp "$w/ck4.bin" "$d/checkpoint.bin"; flip "$d/checkpoint.bin" $((state + ss + 1000))
refused "lattice state byte altered" "checkpoint.bin is corrupted: its checksum"
size=$(wc -c < "$w/ck4.bin")
head -c $((size / 2)) "$w/ck4.bin" > "$d/checkpoint.bin"
refused "truncated to half" "checkpoint.bin is truncated: $((size / 2)) bytes of $size"
head -c 20 "$w/ck4.bin" > "$d/checkpoint.bin"
refused "truncated inside the header" "checkpoint.bin is truncated"

# foreign checkpoints: another material, another mesostructure, another
# loading before the restart point
cfg a "$w/outb" 1.0e9 5 2 1 4 > "$w/b.cfg"
"$LDPMP" -q run --stop-after 4 "$w/b.cfg" 2>/dev/null
cp "$w/outb/a/checkpoint.bin" "$d/checkpoint.bin"
refused "written under E = 1e9" "material.E is 1000000000.0 in the checkpoint but 3000000000.0 in the input"
cfg a "$w/outc" 3.0e9 6 2 1 4 > "$w/c.cfg"
"$LDPMP" -q run --stop-after 4 "$w/c.cfg" 2>/dev/null
cp "$w/outc/a/checkpoint.bin" "$d/checkpoint.bin"
refused "written for another mesostructure (seed 6)" "particles.seed is 6 in the checkpoint but 5 in the input"
sed 's/steps = 6; }/steps = 5; }/' "$w/a.cfg" > "$w/a5.cfg"
cp "$w/ck4.bin" "$d/checkpoint.bin"
"$LDPMP" run --restart "$w/a5.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "loading up to that step differs" "$w/err" && cmp -s "$d/run.csv" "$w/csv4"
ok $? "loading changed before the restart point: exit 2 ($(head -c 200 "$w/err"))"

# output settings changed (vtk_every 2 -> 3, checkpoint_every 1 -> 2) and
# the loading extended after the restart point: accepted; the series lists
# every frame on disk and no other; the results equal the uninterrupted run
cp "$w/ck4.bin" "$d/checkpoint.bin"
: > "$d/checkpoint.bin.tmp.999999999"
cfg a "$w/out" 3.0e9 5 3 2 4 > "$w/a3.cfg"
"$LDPMP" -q run --restart "$w/a3.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 0 ] && [ "$(untimed "$d/run.csv")" = "$(untimed "$w/out/ref/run.csv")" ]
ok $? "restart with vtk_every and checkpoint_every changed: exit 0, run.csv equals the uninterrupted run ($(head -c 160 "$w/err"))"
listed=$(grep -o 'file="[^"]*"' "$d/nodes.pvd" | sed 's/file="//; s/"//' | sort | tr '\n' ' ')
ondisk=$(cd "$d" && ls nodes_*.vtu | sort | tr '\n' ' ')
missing=0; for f in $listed; do [ -e "$d/$f" ] || missing=1; done
[ "$listed" = "$ondisk" ] && [ $missing -eq 0 ] && [ -n "$listed" ]
ok $? "nodes.pvd lists exactly the frames on disk ($listed)"
[ ! -e "$d/checkpoint.bin.tmp.999999999" ]
ok $? "a stale checkpoint temporary of a dead process is removed at start"

# a stop off the output cadence (the path of SIGINT: the stop callback):
# its frame is listed again after the restart
cfg s "$w/out" 3.0e9 5 2 1 4 > "$w/s.cfg"
"$LDPMP" -q run --stop-after 3 "$w/s.cfg" 2>/dev/null
"$LDPMP" -q run --restart "$w/s.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 0 ] && grep -q 'file="nodes_000003.vtu"' "$w/out/s/nodes.pvd" && [ -e "$w/out/s/nodes_000003.vtu" ]
ok $? "the frame of the stopped step 3 is listed after the restart"

# full disk: a tmpfs just larger than the first frame; rows fill it
mnt="$w/full"; mkdir -p "$mnt"
if mount -t tmpfs -o size=1m tmpfs "$mnt" 2>/dev/null; then
  cfg f "$w/probe" 3.0e9 5 0 0 4 > "$w/probe.cfg"
  "$LDPMP" -q run --stop-after 1 "$w/probe.cfg" 2>/dev/null
  # everything a run writes before its first row (not step 1's frame or
  # the checkpoint of the stop)
  frame=$(cd "$w/probe/f" && du -ck $(ls | grep -v -e '_000001\.vtu$' -e '^checkpoint\.bin$') | tail -n 1 | cut -f1)
  umount "$mnt"
  mount -t tmpfs -o size=$(( frame + 28 ))k tmpfs "$mnt"
  cfg f "$mnt" 3.0e9 5 0 0 400 > "$w/f.cfg"
  "$LDPMP" -q run "$w/f.cfg" >/dev/null 2>"$w/err"; rc=$?
  last=$(tail -n 1 "$mnt/f/run.csv" | cut -d, -f1)
  fields=$(tail -n 1 "$mnt/f/run.csv" | awk -F, '{ print NF }')
  want=$(head -n 1 "$mnt/f/run.csv" | awk -F, '{ print NF }')
  [ $rc -eq 1 ] && [ "$(tail -c 1 "$mnt/f/run.csv" | od -An -c | tr -d ' ')" = '\n' ] &&
    [ "$fields" = "$want" ] && grep -q "No space left on device" "$w/err" &&
    grep -q "run.csv complete to step $last" "$w/err"
  ok $? "full disk: exit 1, run.csv ends at a complete row (step $last, $fields fields), named in the message ($(tail -c 300 "$w/err" | tr '\n' ' '))"
  umount "$mnt"
  mount -t tmpfs -o size=$(( frame + 8 ))k tmpfs "$mnt"
  cfg f "$mnt" 3.0e9 5 0 1 400 > "$w/f.cfg"
  "$LDPMP" -q run "$w/f.cfg" >/dev/null 2>"$w/err"; rc=$?
  [ $rc -eq 1 ] && grep -q "cannot write checkpoint .*: No space left on device" "$w/err"
  ok $? "full disk during a checkpoint: ENOSPC named ($(tail -c 240 "$w/err" | tr '\n' ' '))"
  umount "$mnt"; mnt=""
else
  mnt=""
  skip "full disk: cannot mount a tmpfs here (the CSV's own test injects the failure)"
  skip "full disk during a checkpoint: cannot mount a tmpfs here"
fi

echo "1..$n"
[ $failed -eq 0 ]
