#!/usr/bin/env bash
# Tests the qavatar command line's dispatch on a throw-away prefix with fake verbs.
set -u
cli=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/bin" "$tmp/lib/qavatar/verbs" "$tmp/lib/qavatar/bench"
cp "$cli" "$tmp/bin/qavatar"
printf '#!/bin/sh\necho "hello $*"\n' > "$tmp/lib/qavatar/verbs/greet"
printf '#!/bin/sh\necho "{\\"bench\\":\\"fake\\"}"\nexit 0\n' > "$tmp/lib/qavatar/bench/bench_fake"
chmod +x "$tmp/lib/qavatar/verbs/greet" "$tmp/lib/qavatar/bench/bench_fake"
q="$tmp/bin/qavatar"
export AMENT_PREFIX_PATH="" CMAKE_PREFIX_PATH=""
. "$(dirname "$0")/check.sh"
check "verb dispatch passes args" 0 "hello a b" "$q" greet a b
check "help lists installed verbs" 0 "greet" "$q" --help
check "no verb is a usage error" 2 "usage: qavatar" "$q"
check "unknown verb" 2 "unknown verb 'nope'" "$q" nope
check "bench lists" 0 "fake" "$q" bench
check "bench runs" 0 '{"bench":"fake"}' "$q" bench fake
check "unknown bench" 2 "unknown benchmark 'nope'" "$q" bench nope
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
