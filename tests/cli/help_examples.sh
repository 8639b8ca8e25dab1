#!/usr/bin/env bash
# help_examples.sh COLONY ROOT: every example command that a subcommand's
# --help shows, and the shell commands of README.md's tour, run as written
# in a scratch directory that holds a copy of ROOT/jobs (so `jobs/...` and
# `out/...` resolve there; `colony` and `build/colony` are COLONY). Each
# must exit 0, and what it prints must agree with its input: a simulate's
# summary with its scene's stop, a theory --from profile with the run's
# geometry, schema with schemas/scene.schema.json, and so on.
# Not run: the Slurm commands that need a running cluster (slurm submit
# without --dry-run, slurm status, slurm cancel: tests/slurm/slurm.sh runs a
# private one); the tour's Python block (tests/cli/python_docs.sh). Every run
# is short as written (the longest, the paper's sphere to coverage 1, takes
# seconds), so no stop is shortened.
colony=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
root=$2
. "$(dirname "$0")/lib.sh"
cd "$tmp" || exit 1
cp -r "$root/jobs" jobs
mkdir -p bin build schemas
ln -s "$colony" bin/colony
ln -s "$colony" build/colony
export PATH="$tmp/bin:$PATH"
export COLONY_DB="$tmp/colony.db"

# The commands, one a line: the tour's ```sh blocks, then each --help's examples.
/usr/bin/python3 - "$root/README.md" >tour.txt <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
tour = text.split("## A five-minute tour", 1)[1].split("\n## ", 1)[0]
for block in re.findall(r"```sh\n(.*?)```", tour, re.S):
    for line in block.splitlines():
        if line.strip():
            print(line)
EOF
check '[ -s tour.txt ]' "README.md's tour has shell commands"
subcommands=$(colony --help | sed -n '/^commands:/,/^$/p' | awk 'NR > 1 && NF { print $1 }')
check '[ -n "$subcommands" ]' "colony --help lists subcommands"
for c in $subcommands; do
    colony "$c" --help | sed -n '/^examples\{0,1\}:$/,/^$/p' | sed -n 's/^  \(colony .*\)/\1/p'
    if [ "$c" = slurm ]; then
        for s in submit status cancel; do
            colony slurm "$s" --help | sed -n '/^examples\{0,1\}:$/,/^$/p' | sed -n 's/^  \(colony .*\)/\1/p'
        done
    fi
done >help.txt
check '[ "$(wc -l <help.txt)" -ge 10 ]' "the subcommands' --help show examples: $(cat help.txt)"

# Runs one command line; records its output under log/N.
mkdir -p log
n=0
run() {
    n=$((n + 1))
    printf '%s\n' "$1" >"log/$n.cmd"
    bash -c "$1" >"log/$n.out" 2>"log/$n.err"
    local rc=$?
    check '[ $rc -eq 0 ]' "exit $rc: $1: $(head -c 400 "log/$n.err")"
}
needs_cluster() {
    case "$1" in
        *"slurm submit"*--dry-run*) return 1 ;;
        *"slurm submit"* | *"slurm status"* | *"slurm cancel"*) return 0 ;;
    esac
    return 1
}
while IFS= read -r line; do
    needs_cluster "$line" && continue
    run "$line"
done < <(cat tour.txt help.txt)
check '[ $n -ge 20 ]' "ran the tour and the examples ($n commands)"

# What each printed, against what it was given.
/usr/bin/python3 - "$tmp" "$n" "$root" <<'EOF' || fail=1
import json, math, os, re, shlex, subprocess, sys
tmp, n, root = sys.argv[1], int(sys.argv[2]), sys.argv[3]
bad = []
def scene_of(args):
    """The canonical scene of a simulate command's arguments."""
    keep, i = [], 0
    while i < len(args):
        a = args[i]
        if a in ("--out", "--threads"): i += 2; continue
        if a in ("--no-output", "--quiet"): i += 1; continue
        keep.append(a); i += 1
    return json.loads(subprocess.run(["colony", "scene"] + keep, capture_output=True, text=True, check=True).stdout)
def qty(s):  # "1 h" -> 1.0
    return float(str(s).split()[0])
runs = {}  # out dir -> scene
for k in range(1, n + 1):
    cmd = open(f"{tmp}/log/{k}.cmd").read().strip()
    out = open(f"{tmp}/log/{k}.out").read()
    words = shlex.split(cmd.split("#")[0].split("&&")[0])
    if not words: continue
    sub = words[1] if len(words) > 1 else ""
    if sub == "simulate":
        sc = scene_of(words[2:])
        d = words[words.index("--out") + 1] if "--out" in words else "out/" + sc["name"]
        runs[os.path.normpath(d) + "/result.h5"] = sc
        m = re.search(r"t=(\S+) h steps=\d+ cells=(\d+) removed=\d+ coverage=(\S+)", out)
        if not m: bad.append(f"{cmd}: no summary line: {out[:200]}"); continue
        t, cells, cov = float(m[1]), int(m[2]), float(m[3])
        stop = sc["stop"]
        met = [("coverage" in stop and cov >= stop["coverage"]), ("cells" in stop and cells >= stop["cells"]),
               ("time" in stop and t >= qty(stop["time"]) * (1 - 1e-9))]
        if not any(met): bad.append(f"{cmd}: stopped at t={t} cells={cells} coverage={cov}, before its stop {stop}")
        if "coverage" in stop and not ("cells" in stop or "time" in stop) and cov > stop["coverage"] + 0.05:
            bad.append(f"{cmd}: coverage {cov} overshoots the stop {stop['coverage']}")
    elif sub == "theory":
        g = words[2]
        head = [l for l in out.splitlines() if l.startswith("# ")]
        rows = [l.split() for l in out.splitlines() if l and not l.startswith("#") and re.match(r"\s*-?[0-9]", l)]
        if not head or not rows: bad.append(f"{cmd}: no profile: {out[:200]}"); continue
        radius = float(re.search(r"radius (\S+) um", head[0])[1])
        want = None
        if "--from" in words:
            sc = runs.get(os.path.normpath(words[words.index("--from") + 1]))
            if sc is None: bad.append(f"{cmd}: --from a result no command here wrote"); continue
            want = qty(sc["surface"]["radius"]) if g == "sphere" else None
            if "k_g = 0.594 " in head[0]: bad.append(f"{cmd}: k_g is the default, not the run's")
        elif "--radius" not in words: want = 14.0
        if want is not None and abs(radius - want) > 1e-9:
            bad.append(f"{cmd}: profile for radius {radius} um, the run's is {want} um")
        x = [float(r[0]) for r in rows]
        npts = int(words[words.index("--slices") + 1]) if "--slices" in words else 21
        if len(rows) != npts: bad.append(f"{cmd}: {len(rows)} rows, expected {npts}")
        if g == "sphere" and not (0 <= min(x) and max(x) <= math.pi + 1e-3):
            bad.append(f"{cmd}: theta outside [0, pi]: {min(x)} .. {max(x)}")
    elif sub == "scene":
        sc = json.loads(out)
        for a in words:
            if a.startswith("seed="): 
                if sc["seed"] != int(a[5:]): bad.append(f"{cmd}: seed {sc['seed']}")
    elif sub == "schema":
        got = open(f"{tmp}/schemas/scene.schema.json").read()
        ref = open(os.path.join(root, "schemas/scene.schema.json")).read()
        if got != ref: bad.append(f"{cmd}: differs from the repository's schemas/scene.schema.json")
    elif sub == "inspect" and "--format" in words and "csv" in words:
        lines = [l for l in out.splitlines() if l and not l.startswith("#")]
        if len(lines) < 2 or "," not in lines[0]: bad.append(f"{cmd}: no CSV table: {out[:200]}")
    elif sub == "query":
        rows = [l for l in out.splitlines() if l]
        if len(rows) < 2 or any(",done," not in r and not r.startswith("key") for r in rows):
            bad.append(f"{cmd}: expected the sweep's jobs, all done: {out[:300]}")
    elif sub == "growth":
        if not re.search(r"[0-9]", out): bad.append(f"{cmd}: printed no rate")
for b in bad: print("FAILED:", b)
sys.exit(1 if bad else 0)
EOF

# Files the examples say they write.
check '[ -s out/demo-ensembles.csv ]' "aggregate --csv writes the ensembles"
check '[ -s out/sphere/S.png ] && [ -s sphere.png ]' "render writes the pictures"
check '[ -s out/sphere/cells.pvd ] && [ -s out/sphere/cells.xmf ] && [ -s last.xyz ]' "export writes cells.pvd, cells.xmf and last.xyz"
check '[ -s out/demo-report/index.html ] && [ -s out/demo-report/data.js ] && [ -s out/report/data.js ]' "report writes the pages"
check '[ -s out/sphere7/result.h5 ]' "simulate --out writes its result"
check '[ "$(grep -c . last.xyz)" -gt 2 ]' "last.xyz holds a frame"
exit $fail
