#!/bin/sh
# The expected values of examples/facet/README.md that have a closed form,
# compared with what `ldpmp facet` computes for those examples (as SUNDIALS
# compares its examples with their .out files). Reference values come from
# the input parameters and the paper's equations, never from a run:
#  - tension-softening.cfg: the tension peak is f_t = 60 MPa (pure tension
#    on the boundary of Eq. 25 with sigma_t0(pi/2) = f_t, Eq. 30);
#  - shear-compression.cfg: at sigma_N = -50 MPa the shear peak is
#    sigma_s0 = f_s + mu0 f_Nc0 (1 - exp(sigma_N / f_Nc0)) (Eq. 36)
#    = 90 + 0.2 * 150 * (1 - exp(-1/3)) MPa = 98.504 MPa; the history is
#    sampled, so the largest sigma_M seen lies in [sigma_s0 - dsig, sigma_s0]
#    with dsig = E_D deps_M the elastic increment of one step (E_D = E/(1+nu)
#    = 2.222 GPa, deps_M = 0.06/4000), and sigma_N stays at -50 MPa;
#  - creep.cfg: the instantaneous response to the 30 MPa shear step is
#    elastic, eps_M = sigma_M / E_D with E_D = E/(1+nu) = 2.305e9/1.37 Pa,
#    i.e. 0.017831 (README: "elastic 0.01783").
# The README's other figures (relaxation, the end of the creep) are outputs
# of the code with no independent reference and are not compared.
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
: "${LDPMP:?LDPMP must point to the ldpmp binary}"
: "${top_srcdir:=$(cd "$(dirname "$0")/.." && pwd)}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/facet_examples.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT

for ex in tension-softening shear-compression creep; do
  "$LDPMP" facet -q -o "$tmp/$ex.csv" "$top_srcdir/examples/facet/$ex.cfg" ||
    echo "# $ex failed"
done

# columns: t,eps_V,eps_N,eps_M,eps_L,sig_N,sig_M,sig_L,sig_V,sig_ND,...
peak=$(awk -F, 'NR > 1 && $6 > m { m = $6 } END { printf "%.17g", m }' "$tmp/tension-softening.csv")
awk -v p="$peak" 'BEGIN { ft = 60e6; exit !(p <= ft * (1 + 1e-12) && p >= ft * (1 - 5e-4)) }'
ok $? "tension-softening: peak sig_N = $peak Pa = f_t = 6.000e7 Pa (README)"

row=$(awk -F, 'NR > 1 && $7 > m { m = $7; r = $6 "," $7 } END { print r }' "$tmp/shear-compression.csv")
awk -v r="$row" 'BEGIN {
  split(r, a, ","); sN = a[1]; sM = a[2];
  s0 = 90e6 + 0.2 * 150e6 * (1 - exp(-50e6 / 150e6));
  dsig = 3.0e9 / 1.35 * 0.06 / 4000;
  printf "# sigma_s0 = %.9g Pa, one step = %.4g Pa, peak %.9g Pa at sigma_N %.9g Pa\n", s0, dsig, sM, sN;
  exit !(sM <= s0 * (1 + 1e-12) && sM >= s0 - dsig * (1 + 1e-9) &&
         (sN + 50e6) < 1e-6 * 50e6 && (sN + 50e6) > -1e-6 * 50e6) }'
ok $? "shear-compression: peak sig_M within one step below sigma_s0(-50 MPa) = f_s + mu0 f_Nc0 (1 - exp(-1/3)) = 9.850e7 Pa (Eq. 36, README)"

e1=$(awk -F, 'NR == 3 { printf "%.17g", $4 }' "$tmp/creep.csv")
awk -v e="$e1" 'BEGIN { el = 30e6 * 1.37 / 2.305e9; d = e / el - 1; exit !(d < 1e-6 && d > -1e-6) }'
ok $? "creep: strain just after the 30 MPa step eps_M = $e1 = sigma_M (1+nu)/E = 0.01783 (README), to 1e-6"

echo "1..$n"
[ $failed -eq 0 ]
