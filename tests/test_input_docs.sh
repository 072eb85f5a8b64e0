#!/bin/sh
# ldpmp tests: docs/input.md is what the compiled schemas say (regenerate
# with scripts/gen-input-docs when a key changes).
tmp=$(mktemp)
sh "$top_srcdir/scripts/gen-input-docs" "$LDPMP" "$tmp"
echo "1..2"
if [ -s "$tmp" ]; then echo "ok 1 - input reference generated"; else echo "not ok 1 - input reference generated"; fi
if cmp -s "$tmp" "$top_srcdir/docs/input.md"; then
  echo "ok 2 - docs/input.md is current"
else
  echo "not ok 2 - docs/input.md is current (run scripts/gen-input-docs \$LDPMP)"
  diff "$top_srcdir/docs/input.md" "$tmp" | head -20 | sed 's/^/# /'
fi
rm -f "$tmp"
