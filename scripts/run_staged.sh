#!/usr/bin/env bash
# Runs the command lines of `addedmass figure ... --print-commands` (or `compare sweep
# --print-commands`) in their three stages, each stage's lines N at a time: the beds
# (`dem prepare`), then the shared prefixes (`--prefix-only`), then the runs. A stage starts
# only when the one before it has finished, since its lines read what that stage wrote.
#   scripts/run_staged.sh COMMANDS [JOBS] [MAX_D]
# MAX_D [m], if given, skips every line whose scene has an intruder larger than it (a sweep
# computed in pieces: the big beds in a session of their own). Killed, it resumes: print the
# commands again (finished runs are left out) and rerun this.
set -euo pipefail
commands=$1
jobs=${2:-$(nproc)}
max_d=${3:-inf}
keep() {  # the lines of one stage whose scene's intruder is at most max_d
  while IFS= read -r line; do
    scene=$(printf '%s\n' "$line" | grep -o "'[^']*scene.toml'" | head -1 | tr -d "'")
    d=$(awk -F' *= *' '/^\[intruder\]/{s=1;next} /^\[/{s=0} s&&$1=="diameter"{print $2}' "$scene")
    # (an if, not &&: a stage whose last line is skipped must not end the script under set -e)
    if awk -v d="${d:-0.015}" -v m="$max_d" 'BEGIN{exit !(m=="inf" || d+0 <= m+0)}'; then printf '%s\n' "$line"; fi
  done
}
for stage in prepare prefix run; do
  case $stage in
    prepare) grep "'prepare'" "$commands" || true ;;
    prefix) grep -- "'--prefix-only'" "$commands" || true ;;
    run) grep -v "'prepare'" "$commands" | grep -v -- "'--prefix-only'" || true ;;
  esac | keep | tr '\n' '\0' | xargs -0 -r -P "$jobs" -I{} bash -c '{}'
done
