#!/bin/sh
# ldpmp run end to end on a small prism: input errors before any output
# (exit 2), unconstrained rigid-body modes named (exit 2), a tension run with
# CSV/VTK/.pvd output read back by VTK's own reader, restart from a
# checkpoint reproducing the uninterrupted run bit for bit, Newton failure
# after the allowed cuts (exit 1, last converged state written), SIGINT.
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
: "${LDPMP:=./ldpmp}"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-run.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT

# $1 name, $2 directory, $3 boundary, $4 loading, $5 extra solver keys
cfg() {
cat <<CFG
specimen = { shape = "box"; size = [0.010, 0.010, 0.012]; };
particles = { d_min = 2.0e-3; d_max = 3.0e-3; volume_fraction = 0.25; seed = 5; allow_shortfall = true; };
material = {
  E = 3.0e9; nu = 0.3;
  leonov = { chain = ( { E = 0.5e9; theta = 2.0; } ); };
  fracture = { f_t = 20.0e6; f_s = 40.0e6; G_ft = 1500.0; G_fs = 7500.0; mu0 = 0.2; friction = "linear"; };
};
boundary = { $3 };
loading = { $4 };
solver = { rtol = 1e-6; $5 };
output = { name = "$1"; directory = "$2"; vtk_every = 2; checkpoint_every = 1; plot = false; };
CFG
}
PLATENS='platens = ( { name = "bottom"; face = "z-"; }, { name = "top"; face = "z+"; } );'
TENS='segments = ( { duration = 1.0; steps = 6; }, { duration = 1.0; steps = 4; growth = 1.5; } );
  channels = ( { platen = "top"; component = "uz"; control = "displacement"; values = [ 6.0e-5, 6.0e-5 ]; } );'

# 1. bad input: unknown key -> exit 2, FILE:LINE: key path, nothing written
cfg bad "$w/out_bad" "$PLATENS" "$TENS" "bogus_key = 1;" > "$w/bad.cfg"
"$LDPMP" run "$w/bad.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "bad.cfg:[0-9]*: solver.bogus_key" "$w/err" && [ ! -e "$w/out_bad" ]
ok $? "unknown key: exit 2, FILE:LINE: solver.bogus_key, no output ($(head -c 160 "$w/err"))"

# 2. values count mismatch is an input error
cfg bad2 "$w/out_bad" "$PLATENS" 'segments = ( { duration = 1.0; } ); channels = ( { platen = "top"; component = "uz"; values = [ 1e-5, 2e-5 ]; } );' "" > "$w/bad2.cfg"
"$LDPMP" run "$w/bad2.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "loading.channels.\[0\].values: expected one value per segment" "$w/err" && [ ! -e "$w/out_bad" ]
ok $? "one value per segment enforced (exit 2)"

# material.snapback = "refuse" with facets longer than 0.9 l_ch (neat-resin
# f_t, G_ft: l_ch = 0.13 mm): exit 2 naming the key, nothing written
cfg sb "$w/out_sb" "$PLATENS" "$TENS" "" |
  sed 's/fracture = {/snapback = "refuse"; fracture = {/; s/f_t = 20.0e6/f_t = 60.0e6/; s/G_ft = 1500.0/G_ft = 200.0/' > "$w/sb.cfg"
"$LDPMP" run "$w/sb.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "sb.cfg:[0-9]*: material.snapback: .* facets (100.0 %) are longer than 0.9 l_ch" "$w/err" && [ ! -e "$w/out_sb" ]
ok $? "snapback = refuse with long facets: exit 2, material.snapback named, no output ($(head -c 200 "$w/err" | tr '\n' ' '))"

# 3. missing supports: only the pulled platen -> rigid modes named, exit 2
cfg sing "$w/out_sing" 'platens = ( { name = "top"; face = "z+"; contact = "frictionless"; } );' "$TENS" "" > "$w/sing.cfg"
"$LDPMP" run "$w/sing.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "rigid-body mode" "$w/err" && grep -q "translation" "$w/err" && [ ! -e "$w/out_sing/sing/run.csv" ]
ok $? "frictionless platen only: unconstrained rigid-body modes named, exit 2"

# 4. tension run
cfg tens "$w/out_a" "$PLATENS" "$TENS" "" > "$w/tens.cfg"
"$LDPMP" -q run "$w/tens.cfg" 2>"$w/err"; rc=$?
ok $rc "tension run exits 0 $(head -c 200 "$w/err")"
d="$w/out_a/tens"
rows=$(($(wc -l < "$d/run.csv") - 1))
[ "$rows" -eq 10 ]; ok $? "run.csv has one row per step ($rows)"
head -1 "$d/run.csv" | grep -q "^step,time,top_uz_disp_m,top_uz_force_N,external_work_J,internal_work_J,stored_J,dissipated_J,energy_error"
ok $? "run.csv header"
# energy balance column small, displacement reached
awk -F, 'NR>1 { e = $9 < 0 ? -$9 : $9; if (e > 1e-6) bad = 1 } END { exit bad }' "$d/run.csv"
ok $? "energy balance error |W_ext - W_int| / W below 1e-6 on every step"
tail -1 "$d/run.csv" | awk -F, '{ exit !($3 > 5.99e-5 && $3 < 6.01e-5 && $4 > 0) }'
ok $? "final top displacement 6e-5 m with a positive (tensile) reaction"
[ -s "$d/nodes.pvd" ] && [ -s "$d/facets.pvd" ] && [ -s "$d/facets_000010.vtu" ] && ! ls "$d"/*.tmp.* >/dev/null 2>&1
ok $? ".pvd collections and the last step's .vtu written, no temporary files left"

if [ -n "$PYTHON_VTK" ]; then
  "$PYTHON_VTK" - "$d" <<'PY' > "$w/py" 2>&1
import sys, os, xml.etree.ElementTree as ET
import vtk
from vtk.util.numpy_support import vtk_to_numpy
d = sys.argv[1]
for pvd, fields in (("nodes.pvd", ["displacement_m", "rotation_rad"]),
                    ("facets.pvd", ["crack_opening_m", "damage", "sigma_N_Pa", "sigma_T_Pa", "eps_V",
                                    "creep_strain", "nodes", "normal", "area_m2"])):
    sets = ET.parse(os.path.join(d, pvd)).getroot().findall(".//DataSet")
    assert len(sets) == 6, (pvd, len(sets))      # steps 0,2,4,6,8,10
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(d, sets[-1].get("file")))
    r.Update()
    g = r.GetOutput()
    data = g.GetPointData() if pvd == "nodes.pvd" else g.GetCellData()
    for f in fields:
        a = data.GetArray(f)
        assert a is not None, (pvd, f)
    if pvd == "nodes.pvd":
        x = vtk_to_numpy(g.GetPoints().GetData())
        u = vtk_to_numpy(data.GetArray("displacement_m"))
        top = x[:, 2] > x[:, 2].max() - 1e-9
        bot = x[:, 2] < 1e-9
        assert abs(u[top, 2].mean() - 6e-5) < 1e-12 and abs(u[bot, 2]).max() < 1e-15
    else:
        assert g.GetNumberOfPoints() < g.GetNumberOfCells() * 3   # shared points
        assert float(vtk_to_numpy(data.GetArray("damage")).max()) > 0.0
print("vtk ok", g.GetNumberOfCells())
PY
  grep -q "vtk ok" "$w/py"; ok $? "VTK reader opens the series with the expected fields and values ($(tail -c 200 "$w/py"))"
else
  echo "ok $((n=n+1)) - # SKIP no Python with vtk"
fi

# 5. restart bit for bit: stop after step 7 (facets cracked at step 6, so the
#    checkpoint holds damage and pending volumetric-strain drops), restart,
#    compare with run a
cfg tens "$w/out_b" "$PLATENS" "$TENS" "" > "$w/tensb.cfg"
"$LDPMP" -q run --stop-after 7 "$w/tensb.cfg" 2>"$w/err"; rc=$?
rows=$(($(wc -l < "$w/out_b/tens/run.csv") - 1))
[ $rc -eq 0 ] && [ "$rows" -eq 7 ] && [ -s "$w/out_b/tens/checkpoint.bin" ]
ok $? "--stop-after 7: 7 rows and a checkpoint"
echo "99,9,9,9" >> "$w/out_b/tens/run.csv"   # a row written after the checkpoint must go
"$LDPMP" -q run --restart "$w/tensb.cfg" 2>"$w/err"; rc=$?
ok $rc "--restart continues to the end $(head -c 200 "$w/err")"
cmp -s "$w/out_a/tens/checkpoint.bin" "$w/out_b/tens/checkpoint.bin"
ok $? "final checkpoint (all DOFs and facet states) identical bit for bit"
cut -d, -f1-17 "$w/out_a/tens/run.csv" > "$w/a.csv"; cut -d, -f1-17 "$w/out_b/tens/run.csv" > "$w/b.csv"
cmp -s "$w/a.csv" "$w/b.csv"
ok $? "run.csv identical to the uninterrupted run (all columns except timings)"
cmp -s "$w/out_a/tens/facets_000010.vtu" "$w/out_b/tens/facets_000010.vtu"
ok $? "last facets .vtu identical"

# 5a. a checkpoint of another mesostructure is refused (exit 2)
sed 's/seed = 5;/seed = 6;/' "$w/tensb.cfg" > "$w/tensd.cfg"
"$LDPMP" -q run --restart "$w/tensd.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "checkpoint" "$w/err"
ok $? "--restart with another seed: checkpoint refused, exit 2 ($(head -c 160 "$w/err"))"

# 5b. thread count does not change a bit (facet loop in OpenMP)
cfg tens "$w/out_c" "$PLATENS" "$TENS" "" > "$w/tensc.cfg"
"$LDPMP" -q run --threads 1 "$w/tensc.cfg" 2>"$w/err" &&
  cmp -s "$w/out_a/tens/checkpoint.bin" "$w/out_c/tens/checkpoint.bin"
ok $? "--threads 1 reproduces the default-threads run bit for bit"

# 6. Newton failure: force control beyond the strength -> exit 1, last state written
cfg fail "$w/out_f" "$PLATENS" 'segments = ( { duration = 1.0; steps = 4; } );
  channels = ( { platen = "top"; component = "uz"; control = "force"; values = [ 6.0e3 ]; } );' "max_iterations = 8; max_cuts = 2;" > "$w/fail.cfg"
"$LDPMP" -q run "$w/fail.cfg" 2>"$w/err"; rc=$?
[ $rc -eq 1 ] && grep -q "no convergence after 2 step cuts" "$w/err" && grep -q "last converged step" "$w/err" && [ -s "$w/out_f/fail/checkpoint.bin" ]
ok $? "force beyond the peak: exit 1 after the cuts, last converged state written ($(head -c 300 "$w/err"))"

# 7. SIGINT: finish the step, write output and checkpoint, exit 1
cfg sig "$w/out_s" "$PLATENS" 'segments = ( { duration = 1.0; steps = 400; } );
  channels = ( { platen = "top"; component = "uz"; control = "displacement"; values = [ 1.0e-5 ]; } );' "" > "$w/sig.cfg"
"$LDPMP" -q run "$w/sig.cfg" 2>"$w/err" &
pid=$!
i=0; while [ ! -s "$w/out_s/sig/run.csv" ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i+1)); done
sleep 0.5
kill -INT $pid; wait $pid; rc=$?
rows=$(($(wc -l < "$w/out_s/sig/run.csv") - 1))
[ $rc -eq 1 ] && grep -q "interrupted at step" "$w/err" && [ -s "$w/out_s/sig/checkpoint.bin" ] && [ "$rows" -lt 400 ]
ok $? "SIGINT: exit 1 after $rows steps with checkpoint ($(head -c 200 "$w/err"))"

echo "1..$n"
[ $failed -eq 0 ]
