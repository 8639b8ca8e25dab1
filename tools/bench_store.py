#!/usr/bin/python3
"""The benchmark results store (docs/benchmarks.tsv) and the pages made from it.

Every figure the project states about its speed is a row of docs/benchmarks.tsv:
which claim it backs, the figure, its spread, the commit and machine it was
measured on, when, the load average around the run and the exact command.
tools/bench --record appends rows; `tools/bench --summary` rewrites
docs/benchmarks.md (the newest row of each claim) and the block of README.md
between <!-- bench:begin --> and <!-- bench:end --> (the claims of README_CLAIMS);
`tools/bench --summary --check` changes nothing and fails, with a diff, where
either differs from what it would write.

  bench_store.py summary [--check] [--root DIR]
  bench_store.py record --claim ID --what TEXT --figure X --unit U [--spread S]
                 [--commit C] [--load L] [--command CMD] [--note N] [--root DIR]
  bench_store.py machine          the machine, as a row names it
  bench_store.py load             the 1, 5 and 15 minute load averages
"""
import argparse, datetime, difflib, os, re, subprocess, sys, tempfile

FIELDS = ["claim", "what", "figure", "spread", "unit", "commit", "machine", "date", "load", "command", "note"]
STORE = "docs/benchmarks.tsv"
PAGE = "docs/benchmarks.md"
README = "README.md"
BEGIN, END = "<!-- bench:begin -->", "<!-- bench:end -->"
# the claims README.md shows, in this order (at most five)
README_CLAIMS = ["sphere", "flat2048", "threads4096", "threads20000", "against.sphere"]
# the order of the page's table: these first, then every other claim in the order it first appears
PAGE_ORDER = README_CLAIMS + ["against.flat2048", "against.threads4096", "against.runner", "runner"]


def machine():
    """'AMD EPYC, 2 cores, AVX2': lscpu's model name, the core count and the widest vector class."""
    model, flags = "", ""
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, env=dict(os.environ, LC_ALL="C")).stdout
        for line in out.splitlines():
            k, _, v = line.partition(":")
            if k.strip() == "Model name" and not model:
                model = v.strip()
            elif k.strip() == "Flags":
                flags = v
    except OSError:
        pass
    if not model or not flags:
        for line in open("/proc/cpuinfo"):
            k, _, v = line.partition(":")
            if k.strip() == "model name" and not model:
                model = v.strip()
            elif k.strip() == "flags" and not flags:
                flags = v
    f = set(flags.split())
    cls = "AVX-512" if "avx512f" in f else "AVX2" if "avx2" in f else "no AVX2"
    return f"{model or 'unknown CPU'}, {os.cpu_count()} cores, {cls}"


def load():
    return " ".join(open("/proc/loadavg").read().split()[:3])


def timed_run(cmd, cwd, env=None):
    """(wall seconds, digest of the summary line or '-') of one run of CMD; exits with its error on failure."""
    import time
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"bench: {' '.join(cmd)} failed (exit {p.returncode}):\n{p.stderr.strip()[-2000:]}")
    m = re.search(r"digest=([0-9a-f]+)", p.stdout)
    return wall, (m.group(1) if m else "-")


def clean(s):
    return re.sub(r"[\t\r\n]+", " ", str(s)).strip()


def read_rows(root):
    path = os.path.join(root, STORE)
    rows = []
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    if not lines or lines[0].split("\t") != FIELDS:
        sys.exit(f"bench: {STORE}: the first line must be the header: {' '.join(FIELDS)}")
    for n, line in enumerate(lines[1:], start=2):
        if not line.strip() or line.startswith("#"):
            continue
        cells = line.split("\t")
        if len(cells) != len(FIELDS):
            sys.exit(f"bench: {STORE}:{n}: {len(cells)} fields, not {len(FIELDS)}")
        row = dict(zip(FIELDS, cells))
        row["_line"] = n
        rows.append(row)
    return rows


def record(root, **kw):
    row = {k: clean(kw.get(k) or "") for k in FIELDS}
    for k in ("claim", "what", "figure", "unit"):
        if not row[k]:
            sys.exit(f"bench: a row needs a {k}")
    row["machine"] = row["machine"] or machine()
    row["date"] = row["date"] or datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")
    row["load"] = row["load"] or load()
    for k in ("spread", "commit", "command", "note"):
        row[k] = row[k] or "-"
    path = os.path.join(root, STORE)
    if not os.path.exists(path):
        with open(path, "w", encoding="utf-8") as f:
            f.write("\t".join(FIELDS) + "\n")
    with open(path, "a", encoding="utf-8") as f:
        f.write("\t".join(row[k] for k in FIELDS) + "\n")
    print(f"recorded in {STORE}: {row['claim']} = {row['figure']} {row['unit']}", file=sys.stderr)


def current(rows):
    """The newest row of each claim (by date; of rows with the same date, the later line)."""
    best = {}
    for r in rows:
        b = best.get(r["claim"])
        if b is None or (r["date"], r["_line"]) >= (b["date"], b["_line"]):
            best[r["claim"]] = r
    first = []
    for r in rows:
        if r["claim"] not in first:
            first.append(r["claim"])
    order = [c for c in PAGE_ORDER if c in best] + [c for c in first if c not in PAGE_ORDER]
    return [best[c] for c in order]


def cell(s):
    return s.replace("|", "\\|")


def figure(r):
    u = r["unit"]
    return f"{r['figure']}{'' if u in ('×', '%') else ' '}{u}"


def code(cmd):
    return "-" if cmd == "-" else "`" + cmd.replace("`", "'") + "`"


def page(rows):
    cur = current(rows)
    out = ["# Benchmarks", "",
           "<!-- written by tools/bench --summary from docs/benchmarks.tsv; edit that file (or record a run), not this page -->", "",
           "Every speed figure the project states is a row of",
           "[benchmarks.tsv](benchmarks.tsv), appended by the run that measured it",
           "(`tools/bench --against REV --record`, `tools/bench --threads --record`).",
           "This page and the table in README.md show the newest row of each claim;",
           "older rows stay in the file. `tools/bench --summary` rewrites both, and",
           "`tools/bench --summary --check` (a test) fails when either differs from",
           "the file.", "",
           "Wall time is that of the whole process. The machines are shared virtual",
           "machines whose wall times vary by about 10% from run to run, more when",
           "the load average (1, 5 and 15 minutes, before and after the run) is above",
           "the core count; a figure is the median of the runs and its spread their",
           "range. A ratio new/old is the median of the rounds' ratios, each round",
           "running both builds one after the other.", "",
           "Rows noted \"from the earlier page\" or \"from the earlier README table\"",
           "were measured before the file existed and copied from docs/benchmarks.md",
           "and README.md as they stood at commit a4b022f, with the date and machine",
           "those gave; their commit is the one that wrote the figure down (\"≤ e2f8b06\":",
           "that commit or an earlier one). They have not been measured again since.", "",
           "| claim | what | figure | spread | commit | machine | date (UTC) | load | command | note |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in cur:
        out.append("| " + " | ".join(cell(x) for x in [
            r["claim"], r["what"], figure(r), r["spread"], r["commit"], r["machine"], r["date"], r["load"],
            code(r["command"]), r["note"]]) + " |")
    older = len(rows) - len(cur)
    out += ["", f"({len(rows)} rows in the file, {older} of them superseded by a newer row of the same claim.)", ""]
    return "\n".join(out)


def load_short(s):
    """'14.34 10.39 5.68 before, 15.60 13.15 10.83 after' -> '14.3 before, 15.6 after' (the 1-minute averages)."""
    m = re.fullmatch(r"([\d.]+) [\d.]+ [\d.]+ before, ([\d.]+) [\d.]+ [\d.]+ after", s)
    return f"{float(m.group(1)):.1f} before, {float(m.group(2)):.1f} after" if m else s


def readme_block(rows):
    cur = {r["claim"]: r for r in current(rows)}
    shown = [cur[c] for c in README_CLAIMS if c in cur][:5]
    out = [BEGIN, "<!-- written by tools/bench --summary from docs/benchmarks.tsv -->", "",
           "| what | figure | load average | commit | command |", "|---|---|---|---|---|"]
    for r in shown:
        fig = figure(r) + (f" ({r['spread']})" if r["spread"] != "-" else "")
        out.append("| " + " | ".join(cell(x) for x in [r["what"], fig, load_short(r["load"]), r["commit"], code(r["command"])]) + " |")
    where = {}
    for r in shown:
        where.setdefault(r["machine"], []).append(r["date"][:10])
    out.append("")
    if not shown:
        out.append("No figures recorded yet.")
    else:
        out.append("Measured on " + "; ".join(
            f"{m} ({', '.join(sorted(set(d)))})" for m, d in where.items()) + ", a machine shared with other work: a load average above its core"
            " count makes the wall times longer, their spread wider and two threads slower than one"
            " (docs/performance.md, shared machines).")
    out.append(END)
    return "\n".join(out)


def splice(text, block):
    """README.md's text with its marked block replaced; None if the markers are missing."""
    i, j = text.find(BEGIN), text.find(END)
    if i < 0 or j < i or text.count(BEGIN) != 1 or text.count(END) != 1:
        return None
    return text[:i] + block + text[j + len(END):]


def summary(root, check):
    rows = read_rows(root)
    want_page = page(rows)
    readme_path = os.path.join(root, README)
    text = open(readme_path, encoding="utf-8").read()
    want_readme = splice(text, readme_block(rows))
    if want_readme is None:
        sys.exit(f"bench: {README} needs exactly one {BEGIN} and one {END} line")
    page_path = os.path.join(root, PAGE)
    have_page = open(page_path, encoding="utf-8").read() if os.path.exists(page_path) else ""
    if not check:
        if have_page != want_page:
            with open(page_path + ".tmp.bench", "w", encoding="utf-8") as f:
                f.write(want_page)
            os.replace(page_path + ".tmp.bench", page_path)
            print(f"bench: wrote {PAGE}", file=sys.stderr)
        if text != want_readme:
            # only the block changes; the rest of the file is read and written back as it is now
            text = open(readme_path, encoding="utf-8").read()
            new = splice(text, readme_block(rows))
            with open(readme_path + ".tmp.bench", "w", encoding="utf-8") as f:
                f.write(new)
            os.replace(readme_path + ".tmp.bench", readme_path)
            print(f"bench: wrote the block of {README}", file=sys.stderr)
        return 0
    # --check: write what it would generate into a scratch directory and compare
    bad = 0
    with tempfile.TemporaryDirectory() as d:
        for name, have, want in ((PAGE, have_page, want_page), (README, text, want_readme)):
            gen = os.path.join(d, os.path.basename(name))
            with open(gen, "w", encoding="utf-8") as f:
                f.write(want)
            if have != want:
                bad = 1
                sys.stdout.writelines(difflib.unified_diff(
                    have.splitlines(True), want.splitlines(True), fromfile=name, tofile=name + " (from " + STORE + ")"))
                print(f"bench: {name} differs from what tools/bench --summary writes from {STORE}")
    if not bad:
        print(f"bench: {PAGE} and the block of {README} match {STORE}")
    return bad


def main():
    ap = argparse.ArgumentParser(prog="bench_store.py")
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("summary")
    s.add_argument("--check", action="store_true")
    s.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    r = sub.add_parser("record")
    r.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    for k in FIELDS:
        r.add_argument("--" + k)
    sub.add_parser("machine")
    sub.add_parser("load")
    a = ap.parse_args()
    if a.cmd == "summary":
        return summary(os.path.normpath(a.root), a.check)
    if a.cmd == "record":
        record(os.path.normpath(a.root), **{k: getattr(a, k) for k in FIELDS})
        return 0
    print(machine() if a.cmd == "machine" else load())
    return 0


if __name__ == "__main__":
    sys.exit(main())
