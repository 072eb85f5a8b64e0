#!/bin/sh
# ldpmp tests: the `ldpmp verify` command line (help, list, usage errors,
# unknown study name). Does not run the studies (make verify does).
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
out=$("$LDPMP" verify --help); rc=$?
[ $rc -eq 0 ] && echo "$out" | grep -q "Usage: ldpmp verify"; ok $? "verify --help: usage, exit 0"
echo "$out" | grep -q -- "--quick"; ok $? "verify --help documents --quick"
"$LDPMP" verify --help-input >/dev/null; ok $? "verify --help-input: exit 0"
out=$("$LDPMP" verify --list); rc=$?
[ $rc -eq 0 ] && echo "$out" | grep -q "^01-linear-chain"; ok $? "verify --list names the studies"
"$LDPMP" verify no-such-study >/dev/null 2>err.$$; rc=$?
[ $rc -eq 2 ] && grep -q "unknown study 'no-such-study'" err.$$; ok $? "unknown study name: exit 2 with a message"
"$LDPMP" verify --frobnicate >/dev/null 2>err.$$; rc=$?
[ $rc -eq 2 ] && grep -q "unknown option" err.$$; ok $? "unknown option: exit 2"
rm -f err.$$
echo "1..$n"
[ $failed -eq 0 ]
