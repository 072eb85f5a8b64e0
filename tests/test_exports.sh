#!/bin/sh
# libldpmp exports exactly its public API: every dynamic symbol the shared
# library defines is a function or object declared in include/ldpmp/*.h
# (internal functions are hidden: -fvisibility=hidden, and the public
# headers open LDPMP_BEGIN_DECLS). Prints TAP; skipped without a shared
# library or nm.
: "${top_srcdir:=$(cd "$(dirname "$0")/.." && pwd)}"
: "${top_builddir:=.}"
so=$(ls "$top_builddir"/.libs/libldpmp.so 2>/dev/null)
if [ -z "$so" ] || ! command -v nm >/dev/null 2>&1; then
  echo "1..0 # SKIP no shared libldpmp or no nm"; exit 0
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/exports.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
# defined dynamic symbols, without the linker's and OpenMP's own
nm -D --defined-only "$so" | awk '{ print $3 }' |
  grep -v '^_\|^\.gomp_critical_user_\|^__bss_start$\|^_edata$\|^_end$' |
  sort -u > "$tmp/exported"
# identifiers declared in the public headers
cat "$top_srcdir"/include/ldpmp/*.h | grep -o '\bldpmp_[a-z0-9_]*' | sort -u > "$tmp/declared"
extra=$(comm -23 "$tmp/exported" "$tmp/declared" | tr '\n' ' ')
n=$(wc -l < "$tmp/exported")
echo "1..2"
if [ -z "$extra" ]; then echo "ok 1 - all $n exported symbols are public API"; else
  echo "not ok 1 - exported but not in include/ldpmp/: $extra"; fi
missing=0
for f in ldpmp_driver_create ldpmp_solver_solve ldpmp_lattice_evaluate ldpmp_facet_advance ldpmp_input_open; do
  grep -qx "$f" "$tmp/exported" || missing=$((missing+1))
done
if [ $missing -eq 0 ]; then echo "ok 2 - the public entry points are exported"; else
  echo "not ok 2 - $missing public entry points not exported"; fi
[ -z "$extra" ] && [ $missing -eq 0 ]
