"""scene-keys: the table of scene keys in docs/scenes.md, from the JSON Schema.

  tools/scene-keys [--colony build/colony]          print the table
  tools/scene-keys --colony build/colony --write    rewrite it in docs/scenes.md

The schema (`colony schema scene`) is generated from the keys' own tables
(src/input/scene_schema.c, and each effect's file for effects.<name>), so the
documentation, the decoder and the schema come from one source;
tests/cli/scene_keys.sh checks that docs/scenes.md holds exactly this table.
"""
import argparse
import json
import os
import subprocess
import sys

from . import TOOLS

HEAD = "| key | type | default | meaning |\n|---|---|---|---|\n"


def kind(v):
    """The type column: map, one of a, b, quantity, number, ..."""
    if "anyOf" in v:
        return "map"
    if "enum" in v:
        return "one of " + ", ".join(v["enum"])
    t = v.get("type")
    if t == "string" and "pattern" in v:
        return "quantity"
    if t == "array" and "enum" in v.get("items", {}):
        return "list of " + ", ".join(v["items"]["enum"])
    return t


def default(v):
    if "default" not in v:
        return ""
    d = v["default"]
    if isinstance(d, bool):
        d = "True" if d else "False"
    elif isinstance(d, list):
        d = "[" + ", ".join(str(x) for x in d) + "]"
    return "`%s`" % d


def rows(node, prefix):
    req = set(node.get("required", []))
    for k, v in node.get("properties", {}).items():
        t = kind(v) + (" (required)" if k in req else "")
        yield "| `%s%s` | %s | %s | %s |\n" % (prefix, k, t, default(v), v["description"])
        for a in v.get("anyOf", []):
            if a.get("type") == "object":
                yield from rows(a, prefix + k + ".")
        it = v.get("items")
        if isinstance(it, dict) and it.get("type") == "object":
            yield from rows(it, prefix + k + "[].")


def table(colony):
    out = subprocess.run([colony, "schema", "scene"], check=True, capture_output=True, text=True)
    schema = json.loads(out.stdout)
    return HEAD + "".join(rows(schema["allOf"][0], ""))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--colony", default="build/colony")
    ap.add_argument("--write", action="store_true", help="rewrite the table in docs/scenes.md")
    ap.add_argument("--doc", default=os.path.join(TOOLS, "..", "docs", "scenes.md"))
    a = ap.parse_args()
    t = table(a.colony)
    if not a.write:
        sys.stdout.write(t)
        return
    text = open(a.doc).read()
    start = text.index(HEAD)
    end = start + len(HEAD)
    while text.startswith("| `", end):
        end = text.index("\n", end) + 1
    open(a.doc, "w").write(text[:start] + t + text[end:])


if __name__ == "__main__":
    sys.exit(main())
