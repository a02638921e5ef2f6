#!/bin/bash
# cmake/GitRevision.cmake on throw-away repositories: a clean checkout gives HEAD, a modified
# tracked file adds +dirty (an untracked one does not), a folder outside git gives "unknown", and
# an unchanged revision leaves the header untouched (so nothing recompiles).
#   tests/cmake/git_revision_test.sh SOURCE_DIR
set -euo pipefail
script=${1:?usage: git_revision_test.sh SOURCE_DIR}/cmake/GitRevision.cmake
T=$(mktemp -d /tmp/fingerbench-revision.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
revision_of() {
  cmake -DSOURCE_DIR="$1" -DOUTPUT="$T/revision.h" -P "$script"
  sed -n 's/^#define FINGERBENCH_GIT_REVISION "\(.*\)"$/\1/p' "$T/revision.h"
}

mkdir "$T/repo" "$T/plain"
git -C "$T/repo" init -q
echo one >"$T/repo/file.txt"
git -C "$T/repo" add file.txt
git -C "$T/repo" -c user.name=t -c user.email=t@t commit -q -m one
head=$(git -C "$T/repo" rev-parse HEAD)

[ "$(revision_of "$T/repo")" = "$head" ] || fail "clean: $(revision_of "$T/repo"), not $head"

touch -d '2000-01-01' "$T/revision.h"
revision_of "$T/repo" >/dev/null
[ "$(stat -c %Y "$T/revision.h")" = "$(date -d 2000-01-01 +%s)" ] ||
  fail "an unchanged revision rewrote the header"
echo new >"$T/repo/untracked.txt"
[ "$(revision_of "$T/repo")" = "$head" ] || fail "an untracked file made the tree dirty"
echo two >"$T/repo/file.txt"
[ "$(revision_of "$T/repo")" = "$head+dirty" ] || fail "modified: $(revision_of "$T/repo")"
[ "$(revision_of "$T/plain")" = unknown ] || fail "outside git: $(revision_of "$T/plain")"
echo "PASS: clean, untracked, modified and no-git revisions"
