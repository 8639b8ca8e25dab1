#!/usr/bin/python3
"""tools/bench --threads-threshold: from which colony size two threads pay.

  bench_threshold.py --colony BIN --commit C --command CMD [--rounds N] [--largest N] [--record]

The free flat colony (jobs/scenes/flat.yaml) grows from one cell through
doublings 128 -> 256, ..., largest/2 -> largest. The cost of one doubling
N/2 -> N on one thread is the wall time of the run to N less that of the run
to N/2; on two threads it is the run to N with COLONY_THREADS_MIN_CELLS=N/2
(so that only that doubling is split) less the same one-thread run to N/2.
Each round runs every size on both thread counts, one thread first in even
rounds and two first in odd ones. The threshold is the smallest N/2 from
which every doubling's median speed-up is above 1.05: loops over fewer cells
are better on one thread. Last, the whole run 1 -> largest on one and on
two threads with the threshold the build has (CL_THREADS_MIN_CELLS, or
$COLONY_THREADS_MIN_CELLS when set), and whether the digests agree. With
--record, the threshold and the whole run's speed-up go to
docs/benchmarks.tsv (tools/bench_store.py).
"""
import argparse, os, statistics, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_store  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))


def run(binary, cells, threads, min_cells=None):
    """(wall seconds, digest) of the flat colony grown to CELLS on THREADS threads."""
    env = dict(os.environ)
    if min_cells is not None:
        env["COLONY_THREADS_MIN_CELLS"] = str(min_cells)
    cmd = [binary, "simulate", "jobs/scenes/flat.yaml", "--set", f"stop.cells={cells}", "--threads", str(threads),
           "--no-output", "--quiet"]
    return bench_store.timed_run(cmd, ROOT, env)


def main():
    ap = argparse.ArgumentParser(prog="tools/bench --threads-threshold")
    ap.add_argument("--colony", required=True)
    ap.add_argument("--commit", required=True)
    ap.add_argument("--command", required=True)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--largest", type=int, default=4096)
    ap.add_argument("--record", action="store_true")
    a = ap.parse_args()
    if a.rounds < 1:
        sys.exit("bench: BENCH_ROUNDS must be at least 1")
    sizes = []
    n = 256
    while n <= a.largest:
        sizes.append(n)
        n *= 2
    if not sizes:
        sys.exit("bench: the largest colony must be at least 256 cells")
    load0 = bench_store.load()
    print(f"\nThreads by colony size: the free flat colony's doublings on one and two threads, {a.rounds} rounds "
          f"(on {bench_store.machine()}).\n")
    sys.stdout.flush()
    one = {n: [] for n in [sizes[0] // 2] + sizes}  # run to N on one thread
    two = {n: [] for n in sizes}  # run to N, only N/2 -> N on two threads
    whole = {1: [], 2: []}
    digests = {}  # cells -> the digests of every run to that size (one, when threads change nothing)
    for k in range(a.rounds):
        order = (1, 2) if k % 2 == 0 else (2, 1)
        w, d = run(a.colony, sizes[0] // 2, 1)
        one[sizes[0] // 2].append(w)
        for n in sizes:
            for t in order:
                w, d = run(a.colony, n, 1) if t == 1 else run(a.colony, n, 2, n // 2)
                (one if t == 1 else two)[n].append(w)
                digests.setdefault(n, set()).add(d)
                print(f"  to {n} cells on {t} thread{'s' if t > 1 else ''}: {w:.2f} s", file=sys.stderr, flush=True)
        for t in order:
            w, d = run(a.colony, sizes[-1], t, None)
            whole[t].append(w)
            digests.setdefault(sizes[-1], set()).add(d)
        print(f"(round {k + 1} of {a.rounds} done)", file=sys.stderr, flush=True)
    load1 = bench_store.load()

    print("| doubling | one thread (s, median) | two threads (s, median) | speed-up (median of the rounds, range) |")
    print("|---|---|---|---|")
    speedup = {}
    for n in sizes:
        ups, c1, c2 = [], [], []
        for k in range(a.rounds):
            base = one[n // 2][k]
            d1, d2 = one[n][k] - base, two[n][k] - base
            c1.append(d1)
            c2.append(d2)
            ups.append(d1 / d2 if d2 > 0 else float("inf"))
        speedup[n] = statistics.median(ups)
        print(f"| {n // 2:,} → {n:,} cells | {statistics.median(c1):.2f} | {statistics.median(c2):.2f} | "
              f"{speedup[n]:.2f} ({min(ups):.2f}–{max(ups):.2f}) |")
    threshold = None
    for n in reversed(sizes):
        if speedup[n] > 1.05:
            threshold = n // 2
        else:
            break
    ups = [o / t for o, t in zip(whole[1], whole[2])]
    print()
    print(f"Two threads pay from {threshold:,} cells." if threshold else
          f"Two threads pay at no size up to {sizes[-1]:,} cells.")
    dig = "the same" if all(len(v) == 1 for v in digests.values()) else "NOT the same"
    print(f"One cell → {sizes[-1]:,} on two threads with the build's threshold: {statistics.median(whole[2]):.2f} s against "
          f"{statistics.median(whole[1]):.2f} s on one, {statistics.median(ups):.2f}× ({min(ups):.2f}–{max(ups):.2f}); "
          f"digests {dig} on one and two threads at every size.")
    print(f"\nload average before: {load0}, after: {load1}")
    if a.record:
        load = f"{load0} before, {load1} after"
        bench_store.record(ROOT, claim="threads.threshold",
                           what="the smallest colony from which two threads beat one at every doubling (free flat colony)",
                           figure=f"{threshold}" if threshold else f">{sizes[-1]}", unit="cells",
                           spread=", ".join(f"{n // 2}→{n}: {speedup[n]:.2f}×" for n in sizes) + f"; {a.rounds} rounds",
                           commit=a.commit, load=load, command=a.command, note=f"digests {dig}")
        bench_store.record(ROOT, claim=f"threads.flat{sizes[-1]}",
                           what=f"free flat colony, one cell to {sizes[-1]:,} cells: two threads against one",
                           figure=f"{statistics.median(ups):.2f}", unit="×",
                           spread=f"{min(ups):.2f}–{max(ups):.2f}, {a.rounds} rounds", commit=a.commit, load=load,
                           command=a.command, note=f"{statistics.median(whole[2]):.2f} s on two threads, "
                           f"{statistics.median(whole[1]):.2f} s on one; digests {dig}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
