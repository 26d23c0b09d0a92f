#!/usr/bin/env bash
# help2man's include file for the man page's COMMANDS section: the --help of every
# subcommand of EXE, found by walking the "Subcommands:" lists of the help itself.
#   app/man_commands.sh EXE OUT
set -euo pipefail
exe=$1
out=$2
walk() {
  local help subs
  help=$("$exe" "$@" --help)
  if [ $# -gt 0 ]; then
    printf '.SS "addedmass %s"\n.nf\n' "$*"
    # troff: a backslash is \e, and a line may not start with . or '
    printf '%s\n' "$help" | sed -e 's/\\/\\e/g' -e "s/^\([.']\)/\\\\\&\1/"
    printf '.fi\n'
  fi
  subs=$(printf '%s\n' "$help" | awk '/^Subcommands:/ {s = 1; next} s && /^  [a-z]/ {print $1} s && /^$/ {s = 0}')
  for sub in $subs; do walk "$@" "$sub"; done
}
{
  printf '[COMMANDS]\n'
  walk
} > "$out.tmp"
mv "$out.tmp" "$out"
