#!/usr/bin/env bash
# The longest functions of the C++ and Python sources, tests included (Universal Ctags'
# function spans: first line to closing brace). The rule is at most 80 lines a function,
# aim 60. Usage: scripts/longest_functions.sh [COUNT] (default 10); exits 1 where one is
# over 80 lines, so it can gate a review.
set -euo pipefail
cd "$(dirname "$0")/.."
count=${1:-10}
command -v ctags >/dev/null || { echo "longest_functions: needs universal-ctags (apt-get install universal-ctags)" >&2; exit 2; }
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp' '*.py' | grep -v '^tests/fuzz/corpus/')
ctags -x --_xformat='%{end} %n %F %N' --kinds-C++=f --kinds-Python=fm --languages=C++,Python "${sources[@]}" 2>/dev/null |
  awk '$1 ~ /^[0-9]+$/ && $2 ~ /^[0-9]+$/ { first = $2; n = $1 - $2 + 1; file = $3; $1 = $2 = $3 = ""; sub(/^ +/, ""); printf "%5d  %s:%d  %s\n", n, file, first, $0 }' |
  sort -rn > /tmp/longest_functions.$$
head -n "$count" /tmp/longest_functions.$$
over=$(awk '$1 > 80' /tmp/longest_functions.$$ | wc -l)
rm -f /tmp/longest_functions.$$
echo "functions over 80 lines: $over"
[ "$over" -eq 0 ]
