#!/usr/bin/env bash
# Every repository path the README and docs/*.md name (in backticks or as a
# Markdown link) exists, and docs/*.md point at nothing outside the
# repository.
set -u
root=$1
fail=0
cd "$root" || exit 1
for doc in README.md docs/*.md; do
  # `path` or (path) starting with a top-level directory of the repository
  for p in $(grep -oE '(`|\()(src|docs|tools|jobs|tests|schemas)/[A-Za-z0-9_./*-]+' "$doc" | sed 's/^[`(]//; s/[.,:;]*$//' | sort -u); do
    case $p in *'*'*) compgen -G "$p" > /dev/null || { echo "$doc names $p, which matches nothing"; fail=1; }; continue ;; esac
    [ -e "$p" ] || [ -e "$(dirname "$doc")/$p" ] || { echo "$doc names $p, which does not exist"; fail=1; }
  done
done
for doc in docs/*.md; do
  if grep -nE '\.\./shared|/work/' "$doc"; then echo "$doc points outside the repository (above)"; fail=1; fi
done
exit $fail
