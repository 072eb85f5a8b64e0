#!/bin/sh
# ldpmp tests: the command line (help, version, usage errors, exit codes).
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
out=$("$LDPMP" --help); rc=$?
echo "$out" | grep -q "Usage: ldpmp" && [ $rc -eq 0 ]; ok $? "--help prints usage, exit 0"
for c in mesh facet run verify; do
  echo "$out" | grep -q "^  $c "; ok $? "--help lists the $c command"
done
"$LDPMP" --version | grep -Eq '^ldpmp [0-9]+\.[0-9]+\.[0-9]+$'; ok $? "--version prints the version"
"$LDPMP" frobnicate >/dev/null 2>err.$$; rc=$?
[ $rc -eq 2 ] && grep -q "unknown command 'frobnicate'" err.$$; ok $? "unknown command: exit 2 with a message"
"$LDPMP" --bogus >/dev/null 2>err.$$; rc=$?
[ $rc -eq 2 ] && grep -q "unknown option '--bogus'" err.$$; ok $? "unknown option: exit 2"
"$LDPMP" >/dev/null 2>err.$$; rc=$?
[ $rc -eq 2 ]; ok $? "no command: exit 2"
rm -f err.$$
echo "1..$n"
[ $failed -eq 0 ]
