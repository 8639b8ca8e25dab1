#!/usr/bin/env bash
# Every repository path that README.md and docs/*.md name exists (links
# relative to the page, paths such as src/jobdb/db.c relative to the
# repository; a * must match something), and no page points outside the
# repository.
# usage: doc_paths.sh ROOT
set -u
root=$1
/usr/bin/python3 - "$root" <<'PY'
import glob, os, re, sys
root = sys.argv[1]
pages = [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "docs", "*.md")))
top = r"(?:src|jobs|docs|schemas|tests|tools)/"
bad = 0
for page in pages:
    text = open(page, encoding="utf-8").read()
    rel = os.path.relpath(page, root)
    names = set()
    for m in re.finditer(r"\]\(([^)\s]+)\)", text):                     # markdown links
        t = m.group(1).split("#")[0]
        if not t or re.match(r"[a-z]+:", t): continue
        names.add((os.path.normpath(os.path.join(os.path.dirname(rel), t)), "link " + m.group(1)))
    for m in re.finditer(r"(?<![\w./-])(" + top + r"[\w.*/+-]*[\w*/])", text):   # paths in the text
        t = m.group(1)
        if re.search(r"NNN|<|%", t): continue
        names.add((os.path.normpath(t), t))
    for m in re.finditer(r"`((?:meson\.build|README\.md|[\w-]+\.(?:yaml|md|sql|json)))`", text):
        t = m.group(1)
        if "/" not in t and os.path.exists(os.path.join(root, t)): continue
        if t in ("README.md", "meson.build"): names.add((t, t))
    for path, said in sorted(names):
        full = os.path.join(root, path)
        ok = glob.glob(full) if "*" in path else os.path.exists(full)
        if not ok:
            print("%s names %s, which the repository does not have" % (rel, said)); bad = 1
    for pat in (r"\.\./shared", r"/work/", r"MODEL\.md", r"DESIGN\.md", r"\bissues? #?\d+"):
        for m in re.finditer(pat, text):
            line = text.count("\n", 0, m.start()) + 1
            print("%s:%d: points outside the repository or at an issue: %s" % (rel, line, m.group(0))); bad = 1
sys.exit(bad)
PY
