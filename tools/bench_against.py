#!/usr/bin/python3
"""tools/bench --against: two builds of colony alternated on the same scenarios.

  bench_against.py --old BIN --old-commit C --new BIN --new-commit C --command CMD
                   [--rounds N] [--record] [SCENARIO...]

Each round runs every scenario on both builds, the old one first in even
rounds and the new one first in odd rounds, so that a drift of the machine's
speed during the run falls on both. Prints markdown: a header naming both
commits, the machine, the date and the command, then per scenario the median
and range of each build's wall time, the median and range of the per-round
ratios new/old, and whether the digests of the final states agree. With
--record, each scenario's median wall time of the new build and its ratio to
the old are appended to docs/benchmarks.tsv (tools/bench_store.py).
"""
import argparse, datetime, os, statistics, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_store  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

# name: (what it measures, colony arguments, or None for the runner)
SCENARIOS = {
    "sphere": ("the paper's sphere, one cell to coverage 1.3 (one paper trial), one thread",
               ["simulate", "jobs/scenes/sphere.yaml", "--no-output", "--quiet"]),
    "flat2048": ("free flat colony, one cell to 2,048 cells, one thread",
                 ["simulate", "jobs/scenes/flat.yaml", "--set", "stop.cells=2048", "--no-output", "--quiet"]),
    "threads4096": ("free flat colony, one cell to 4,096 cells, two threads",
                    ["simulate", "jobs/scenes/flat.yaml", "--set", "stop.cells=4096", "--threads", "2",
                     "--no-output", "--quiet"]),
    "runner": ("tools/bench-runner at a tenth of its size (10,000 jobs, 1,000 outcomes), whole script",
               None),
}
DEFAULT = ["sphere", "flat2048"]


def run_once(binary, name):
    """(wall seconds, digest or '-') of one run of scenario NAME on BINARY."""
    args = SCENARIOS[name][1]
    if args is None:
        env = dict({"COLONY_BENCH_JOBS": "10000", "COLONY_BENCH_OUTCOMES": "1000"}, **os.environ, COLONY_BENCH_BIN=binary)
        cmd = [os.path.join(ROOT, "tools", "bench-runner")]
    else:
        env, cmd = os.environ, [binary] + args
    return bench_store.timed_run(cmd, ROOT, env)


def fmt(x):
    return f"{x:.2f}"


def main():
    ap = argparse.ArgumentParser(prog="tools/bench --against")
    ap.add_argument("--old", required=True)
    ap.add_argument("--old-commit", required=True)
    ap.add_argument("--new", required=True)
    ap.add_argument("--new-commit", required=True)
    ap.add_argument("--command", required=True)
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--record", action="store_true")
    ap.add_argument("scenarios", nargs="*")
    a = ap.parse_args()
    names = a.scenarios or DEFAULT
    for n in names:
        if n not in SCENARIOS:
            ap.error(f"unknown scenario {n} (known: {', '.join(SCENARIOS)})")
    if a.rounds < 1:
        sys.exit("bench: BENCH_ROUNDS must be at least 1")

    load0 = bench_store.load()
    started = datetime.datetime.now(datetime.timezone.utc)
    print("# colony: two builds alternated\n")
    print(f"- new: `{a.new_commit}` ({a.new})")
    print(f"- old: `{a.old_commit}` ({a.old})")
    print(f"- machine: {bench_store.machine()}")
    print(f"- date: {started.strftime('%Y-%m-%d %H:%M')} UTC; load average before: {load0}")
    print(f"- command: `{a.command}`")
    print(f"- {a.rounds} rounds; in each, every scenario on both builds, the old first in even rounds, the new first in odd ones;"
          " wall time of the whole process; scenes from this tree's jobs/scenes")
    sys.stdout.flush()

    res = {n: {"old": [], "new": [], "dold": [], "dnew": []} for n in names}
    builds = {"old": a.old, "new": a.new}
    for k in range(a.rounds):
        for n in names:
            for side in (("old", "new") if k % 2 == 0 else ("new", "old")):
                w, d = run_once(builds[side], n)
                res[n][side].append(w)
                res[n]["d" + side].append(d)
                print(f"  {n} {side}: {w:.2f} s", file=sys.stderr, flush=True)
        print(f"(round {k + 1} of {a.rounds} done)", file=sys.stderr, flush=True)
    load1 = bench_store.load()

    print()
    print("| scenario | old: median (s) | old: range (s) | new: median (s) | new: range (s) | new/old: median of the rounds | new/old: range | digests |")
    print("|---|---|---|---|---|---|---|---|")
    out = {}
    for n in names:
        r = res[n]
        ratios = [b / o for o, b in zip(r["old"], r["new"])]
        do, dn = set(r["dold"]), set(r["dnew"])
        if do == {"-"} and dn == {"-"}:
            dig = "none (no summary line)"
        elif len(do) == 1 and do == dn:
            dig = f"equal ({next(iter(do))[:16]})"
        else:
            dig = ("DIFFER: old " + " ".join(sorted(x[:16] for x in do)) + ", new " + " ".join(sorted(x[:16] for x in dn)))
        med = {s: statistics.median(r[s]) for s in ("old", "new")}
        out[n] = (med, r, ratios, dig)
        print(f"| {n} | {fmt(med['old'])} | {fmt(min(r['old']))}–{fmt(max(r['old']))} | {fmt(med['new'])} | "
              f"{fmt(min(r['new']))}–{fmt(max(r['new']))} | {statistics.median(ratios):.3f} | "
              f"{min(ratios):.3f}–{max(ratios):.3f} | {dig} |")
    print()
    print(f"load average after: {load1} ({bench_store.machine().split(', ')[1]})")

    if a.record:
        load = f"{load0} before, {load1} after"
        for n in names:
            med, r, ratios, dig = out[n]
            what, args = SCENARIOS[n]
            single = ("colony " + " ".join(args)) if args else "tools/bench-runner"
            bench_store.record(ROOT, claim=n, what=what, figure=fmt(med["new"]), unit="s",
                               spread=f"{fmt(min(r['new']))}–{fmt(max(r['new']))} s, {a.rounds} runs",
                               commit=a.new_commit, load=load, command=single,
                               note=f"median of {a.rounds} runs alternated with {a.old_commit} ({a.command})")
            bench_store.record(ROOT, claim="against." + n, what=f"{what}: wall time over that of the build of {a.old_commit}",
                               figure=f"{statistics.median(ratios):.3f}", unit="×",
                               spread=f"{min(ratios):.3f}–{max(ratios):.3f}, {a.rounds} rounds",
                               commit=a.new_commit, load=load, command=a.command,
                               note=f"digests {dig.split(' (')[0]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
