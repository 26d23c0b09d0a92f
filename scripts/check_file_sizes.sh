#!/usr/bin/env bash
# No file over 5 MB in the tree, and none added to the history after 184698c (the last
# commit before this rule; the checkpoints before it stay in the history, where no later
# engine revision reads them). A computation too long for one sitting is cut into pieces
# that fit; its results enter git, its checkpoints do not.
set -euo pipefail
cd "$(dirname "$0")/.."
limit=$((5 * 1024 * 1024))
rule_start=184698c
status=0
while IFS= read -r -d '' path; do
  [ -f "$path" ] || continue
  size=$(stat -c %s "$path")
  if [ "$size" -gt "$limit" ]; then
    echo "check_file_sizes: tracked file $path is $size bytes, over 5 MB" >&2
    status=1
  fi
done < <(git ls-files -z)
if git cat-file -e "$rule_start^{commit}" 2>/dev/null; then
  range="$rule_start..HEAD"
else
  range="HEAD"  # a shallow clone without the rule's start: every commit it has
fi
while read -r commit; do
  while read -r mode type object size path; do
    [ "$type" = blob ] || continue
    if [ "$size" -gt "$limit" ]; then
      echo "check_file_sizes: commit ${commit:0:7} adds $path ($size bytes, over 5 MB)" >&2
      status=1
    fi
  done < <(git diff-tree -r --no-commit-id --diff-filter=AM --root "$commit" |
           awk '{print $4}' | git cat-file --batch-check='%(objectname) %(objecttype) %(objectsize)' |
           paste -d' ' - <(git diff-tree -r --no-commit-id --diff-filter=AM --root "$commit" | cut -f2) |
           awk '{print "-", $2, $1, $3, substr($0, index($0,$4))}')
done < <(git rev-list "$range")
[ "$status" -eq 0 ] && echo "check_file_sizes: no file over 5 MB in the tree or added since $rule_start"
exit "$status"
