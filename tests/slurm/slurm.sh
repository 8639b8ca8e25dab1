#!/usr/bin/env bash
# Sweeps as Slurm job arrays, on a real private cluster (munged, slurmctld and
# slurmd started here under a temporary directory and stopped by PID): the
# digests equal those of `colony run`; a time-limit stop, `scontrol
# requeue`, a TERM from `colony slurm cancel` and a SIGKILL mid-run all end,
# once resumed, with the uninterrupted digests; collecting twice adds
# nothing; a corrupted or foreign outcome file is refused with a message and
# the others are imported; --failed resubmits exactly the unfinished jobs; a
# chunked array runs every job once; a task leaves a job locked by a live
# task alone. If the cluster cannot start, the test FAILS with the reason.
set -u
colony=$(realpath "$1") root=$(realpath "$2")
tmp=$(mktemp -d /tmp/colony-slurm.XXXXXX)
chmod 0711 "$tmp" # munged wants every directory above its socket searchable
. "$root/tests/slurm/cluster.sh"
trap 'cluster_stop "$tmp/cluster"; rm -rf "$tmp"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAILED: $2"; fail=1; fi; }
# reads the database directly (colony query would collect outcomes first)
q() { sqlite3 -readonly "$1" "$2"; }
# waits until COND holds (at most $2 s)
until_true() { local end=$((SECONDS + $2)); until eval "$1"; do [ $SECONDS -lt $end ] || return 1; sleep 0.3; done; }
# the arrays of this cluster have all ended
idle() { [ -z "$(squeue -h -o %i 2>/dev/null)" ]; }
array_of() { q "$1" "SELECT DISTINCT substr(slurm_job, 1, instr(slurm_job, '_') - 1) FROM jobs WHERE slurm_job IS NOT NULL" | tail -1; }

mkdir -p "$tmp/cluster"
if ! cluster_start "$tmp/cluster" 2>"$tmp/cluster.err"; then
  echo "FAILED: the private Slurm cluster did not start: $(cat "$tmp/cluster.err")"
  exit 1
fi
echo "cluster up: $(sinfo -h -o '%P %T %N')"
sweep=$root/tests/sweeps/slurm.yaml long=$root/tests/sweeps/slurm-long.yaml

# the reference: the same jobs through colony run, on this host
mkdir -p "$tmp/ref"
"$colony" submit "$sweep" --db "$tmp/ref/colony.db" >/dev/null
"$colony" submit "$long" --db "$tmp/ref/colony.db" >/dev/null
"$colony" run -j 2 --db "$tmp/ref/colony.db" --quiet || { echo "FAILED: the reference run"; exit 1; }
digests() { q "$1" "SELECT key || ' ' || digest FROM jobs WHERE sweep = '$2' ORDER BY key"; }
ref=$(digests "$tmp/ref/colony.db" slurmtest) ref_long=$(q "$tmp/ref/colony.db" "SELECT digest FROM jobs WHERE sweep = 'slurmlong'")
check '[ "$(wc -l <<<"$ref")" -eq 4 ] && [ ${#ref_long} -eq 64 ]' "reference digests"

# the interruption cases run side by side, each with its own database: T (TERM), R (requeue),
# K (SIGKILL), L (time limit: each checkpoint sleeps so the job outlasts Slurm's 30 s signal check)
# (each checkpoint sleeps 0.5 s in T, R, K, so the job lasts a few seconds more)
for c in T R K; do mkdir -p "$tmp/$c"; COLONY_FAULT=ckpt-sleep=500 "$colony" slurm submit "$long" --db "$tmp/$c/colony.db" >"$tmp/$c/submit.out" 2>&1; done
mkdir -p "$tmp/L"
COLONY_FAULT=ckpt-sleep=1500 "$colony" slurm submit "$long" --db "$tmp/L/colony.db" --time 1 --signal-seconds 59 >"$tmp/L/submit.out" 2>&1
for c in T R K L; do check 'grep -q "submitted 1 jobs as array" "$tmp/$c/submit.out"' "submit ($c): $(cat "$tmp/$c/submit.out")"; done
dir_of() { echo "$(dirname "$1")/$(q "$1" "SELECT dir FROM jobs")"; } # stored relative to the database's folder
# A (below) runs beside them
mkdir -p "$tmp/A"
"$colony" slurm submit "$sweep" --db "$tmp/A/colony.db" --chunk 2 >"$tmp/A/submit.out" 2>&1
# P: a precision sweep: the pilot's array now, the rest once a later slurm submit has decided
mkdir -p "$tmp/P" "$tmp/Pref"
psweep=$root/tests/sweeps/slurm-precision.yaml
"$colony" submit "$psweep" --db "$tmp/Pref/colony.db" >/dev/null && "$colony" run -j 2 --db "$tmp/Pref/colony.db" --quiet || fail=1
"$colony" slurm submit "$psweep" --db "$tmp/P/colony.db" >"$tmp/P/submit.out" 2>&1
check 'grep -q "added 6 jobs, 0 already existed; 6 seeds held back until the pilot" "$tmp/P/submit.out" && grep -q "submitted 6 jobs as array" "$tmp/P/submit.out" && grep -q "2 precision groups wait for their pilot: once its jobs have finished, run colony slurm submit slurmprec again" "$tmp/P/submit.out"' \
  "(P) the pilot goes to Slurm, the rest waits: $(cat "$tmp/P/submit.out")"
# H: a project whose path holds '%' and '$(...)' (Slurm expands one in --output, a shell the
# other): its task runs, logs where the script says, and nothing in the path is run
H="$tmp/H%A%j\$(touch\${IFS}pwned)"
mkdir -p "$H"
printf 'sweep: hpath\nscene: %s/jobs/scenes/demo.yaml\nslurm: {time: "5:00"}\nset: {stop.steps: 200}\n' "$root" >"$tmp/hpath.yaml"
(cd "$tmp" && "$colony" slurm submit "$tmp/hpath.yaml" --db "$H/colony.db" >"$tmp/H.out" 2>&1)
check 'grep -q "submitted 1 jobs as array" "$tmp/H.out"' "a project path with '%' and '\$(' is submitted: $(cat "$tmp/H.out")"
# N: sweep names edited in the database: refused before anything reaches Slurm or the disk
mkdir -p "$tmp/N"
"$colony" submit "$tmp/hpath.yaml" --db "$tmp/N/colony.db" >/dev/null
for name in "x'\$(touch $tmp/pwned)'" '../../../escape'; do
  /usr/bin/python3 -c 'import sqlite3, sys; c = sqlite3.connect(sys.argv[1]); c.execute("UPDATE sweeps SET name = ?", (sys.argv[2],)); c.execute("UPDATE jobs SET sweep = ?", (sys.argv[2],)); c.commit()' "$tmp/N/colony.db" "$name"
  out=$(cd "$tmp" && "$colony" slurm submit --db "$tmp/N/colony.db" 2>&1); rc=$?
  check '[ $rc -eq 1 ] && grep -q "is refused: its sweep.s name is not a name" <<<"$out"' "sweep name '$name' from the database is refused (rc $rc): $out"
done
check '[ -z "$(q "$tmp/N/colony.db" "SELECT slurm_job FROM jobs WHERE slurm_job IS NOT NULL")" ] && [ ! -e "$tmp/N/runs/slurm" ] && ! compgen -G "$tmp/escape*" >/dev/null' "a refused name submits nothing and writes nothing"
for c in T R K; do
  d=$(dir_of "$tmp/$c/colony.db")
  check 'until_true "[ -s $d/checkpoint.sums ] && [ -f $d/lock ]" 60' "($c) the task is running and has checkpointed"
done

# a second task for a job whose lock is live leaves it alone
d=$(dir_of "$tmp/T/colony.db")
list=$(ls "$tmp/T/runs/slurm/"*.list)
check '[ "$(cat "$list")" = "$(q "$tmp/T/colony.db" "SELECT dir FROM jobs")" ]' "the task list names the run directory as the database does, relative: $(cat "$list")"
before=$(stat -c %Y "$d/checkpoint.sums")
out=$("$colony" slurm task --list "$list" --index 0 2>&1)
check 'grep -q "running elsewhere" <<<"$out"' "a second task for a live job says so: $out"
check '[ -f "$d/lock" ] && [ ! -f "$d/outcome.txt" ]' "and leaves the job alone"

# T: colony slurm cancel sends TERM to the batch shell (the task): it checkpoints, says interrupted
out=$("$colony" slurm cancel slurmlong --db "$tmp/T/colony.db" 2>&1)
check 'grep -q "cancelled 1 array" <<<"$out"' "slurm cancel: $out"
# R: scontrol requeue: Slurm stops the task and starts it again (after cred_expire), it resumes
scontrol requeue "$(array_of "$tmp/R/colony.db")_0"
# K: SIGKILL the task's process mid-run: no outcome, the job is lost until resubmitted
d=$(dir_of "$tmp/K/colony.db")
kill -KILL "$(awk '{print $2}' "$d/lock")"
until_true '[ -z "$(squeue -h -j "$(array_of "$tmp/K/colony.db")" -o %i)" ]' 30
st=$("$colony" slurm status --db "$tmp/K/colony.db" 2>&1)
check 'grep -E -q "slurmlong +1 +0 +0 +0 +(1 +0 +0 +0 +0|0 +0 +0 +0 +1)" <<<"$st"' "SIGKILL: slurm status shows the job failed or lost: $st"
check 'grep -q "from scontrol" <<<"$st"' "slurm status says where Slurm's state came from"
for c in T L; do
  d=$(dir_of "$tmp/$c/colony.db")
  check 'until_true "[ -f $d/outcome.txt ]" 60' "($c) the stopped task writes an outcome"
  check 'grep -q "^status interrupted" "$d/outcome.txt"' "($c) the outcome says interrupted: $(head -3 "$d/outcome.txt" 2>/dev/null)"
done
until_true idle 60
# T, K, L: --failed resubmits exactly the unfinished job; all end with the uninterrupted digest
for c in T K L; do
  "$colony" collect --db "$tmp/$c/colony.db" >/dev/null 2>&1
  out=$("$colony" slurm submit --failed --db "$tmp/$c/colony.db" 2>&1)
  check 'grep -q "submitted 1 jobs" <<<"$out"' "($c) --failed resubmits the unfinished job: $out"
done
check 'until_true idle 90' "the resubmitted and requeued tasks end"
for c in T R K L; do
  "$colony" collect --db "$tmp/$c/colony.db" >/dev/null
  d=$(q "$tmp/$c/colony.db" "SELECT digest FROM jobs")
  check '[ "$d" = "$ref_long" ]' "($c) resumed through Slurm: digest $d vs $ref_long"
  check 'grep -q "(resuming)" "$tmp/$c/runs/slurm/logs/"*.out' "($c) the second run resumed from a checkpoint"
  if [ "$c" = T ]; then # stopped cleanly: each attempt's wall time counted once, as in the result
    rw=$(h5dump -m %.6f -a /colony/wall_s "$tmp/$c/$(q "$tmp/$c/colony.db" "SELECT result FROM jobs")" | sed -n 's/.*(0): *//p')
    w=$(q "$tmp/$c/colony.db" "SELECT wall_s FROM jobs")
    check 'awk -v a="$w" -v b="$rw" "BEGIN { exit !(b > 0 && a < b + 0.2 && a > b - 0.2) }"' "($c) the job's wall_s $w s is the result's $rw s"
  fi
  out=$("$colony" slurm submit --failed --db "$tmp/$c/colony.db" 2>&1)
  check 'grep -q "nothing to submit" <<<"$out"' "($c) --failed after everything is done submits nothing: $out"
done

# A: the sweep as a chunked array (2 jobs per task), a corrupted and a foreign outcome
check 'grep -q "submitted 4 jobs as array .* (2 tasks, chunked" "$tmp/A/submit.out"' "chunked submit: $(cat "$tmp/A/submit.out")"
mapfile -t dirs < <(q "$tmp/A/colony.db" "SELECT '$tmp/A/' || dir FROM jobs ORDER BY id")
runs=$(cat "$tmp/A/runs/slurm/logs/"*.out | grep -c ' of slurmtest')
check '[ "$runs" -eq 4 ] && [ "$(cat "$tmp/A/runs/slurm/logs/"*.out | grep " of slurmtest" | sort -u | wc -l)" -eq 4 ]' "the chunked array ran every job once ($runs runs)"
cp "${dirs[0]}/outcome.txt" "$tmp/good0"
sed -i '0,/^slice /s/^slice \([0-9]*\) /slice \1 9/' "${dirs[0]}/outcome.txt"  # one slice row edited
cp "${dirs[2]}/outcome.txt" "$tmp/good2"
cp "${dirs[3]}/outcome.txt" "${dirs[2]}/outcome.txt"                         # another job's outcome
out=$("$colony" collect --db "$tmp/A/colony.db" 2>&1); rc=$?
check '[ $rc -eq 1 ]' "collect exits 1 when it refuses a file"
check 'grep -q "refused ${dirs[0]}/outcome.txt:[0-9]*:1: the checksum does not match" <<<"$out"' "a corrupted outcome is refused, naming the file: $out"
check 'grep -q "refused ${dirs[2]}/outcome.txt: the outcome of job" <<<"$out"' "a foreign outcome is refused, naming the file"
check 'grep -q "collected 2 outcomes" <<<"$out"' "the other two are imported"
check '[ "$(q "$tmp/A/colony.db" "SELECT count(*) FROM slice_stats s JOIN jobs j ON j.id = s.job WHERE j.dir IN ('"'${dirs[0]#$tmp/A/}', '${dirs[2]#$tmp/A/}'"')")" -eq 0 ]' "the refused jobs have no rows"
check '[ "$(q "$tmp/A/colony.db" "SELECT status FROM jobs WHERE dir = '"'${dirs[0]#$tmp/A/}'"'")" = pending ]' "a refused job is unchanged"
cp "$tmp/good0" "${dirs[0]}/outcome.txt"; cp "$tmp/good2" "${dirs[2]}/outcome.txt"
out=$("$colony" collect --db "$tmp/A/colony.db" 2>&1)
check 'grep -q "collected 2 outcomes" <<<"$out"' "the repaired outcomes are imported: $out"
n1=$(q "$tmp/A/colony.db" "SELECT (SELECT count(*) FROM slice_stats) || ' ' || (SELECT count(*) FROM events) || ' ' || (SELECT count(*) FROM summaries)")
out=$("$colony" collect --db "$tmp/A/colony.db" 2>&1)
"$colony" status --db "$tmp/A/colony.db" >/dev/null
n2=$(q "$tmp/A/colony.db" "SELECT (SELECT count(*) FROM slice_stats) || ' ' || (SELECT count(*) FROM events) || ' ' || (SELECT count(*) FROM summaries)")
check 'grep -q "collected 0 outcomes" <<<"$out" && [ "$n1" = "$n2" ]' "collecting twice adds nothing ($n1 vs $n2): $out"
check '[ "$(digests "$tmp/A/colony.db" slurmtest)" = "$ref" ]' "the sweep through Slurm gives the digests of colony run"
"$colony" aggregate slurmtest --db "$tmp/A/colony.db" >/dev/null && "$colony" aggregate slurmtest --db "$tmp/ref/colony.db" >/dev/null
ens="SELECT grp, target, slice, observable, seeds, quote(mean), quote(std) FROM ensembles ORDER BY grp, target, slice, observable"
check '[ -n "$(q "$tmp/A/colony.db" "$ens")" ] && [ "$(q "$tmp/A/colony.db" "$ens")" = "$(q "$tmp/ref/colony.db" "$ens")" ]' "aggregate gives the same ensembles as after colony run"
out=$("$colony" slurm submit "$sweep" --db "$tmp/A/colony.db" 2>&1)
check 'grep -q "nothing to submit" <<<"$out"' "submitting a finished sweep again submits nothing: $out"
# H: done, its log in the folder the script names, nothing run from the path (slurmctld and the
# task both ran in $tmp)
check 'until_true "[ -n \"\$(ls \"\$H\"/runs/*/outcome.txt 2>/dev/null)\" ]" 60' "(H) the task in a '%' and '\$(' project writes its outcome"
"$colony" collect --db "$H/colony.db" >/dev/null 2>&1
check '[ "$(q "$H/colony.db" "SELECT status FROM jobs")" = done ] && ls "$H/runs/slurm/logs/"*_0.out >/dev/null' "(H) done, logged under the project's own path: $(ls "$H/runs/slurm/logs/" 2>&1)"
check '[ ! -e "$tmp/pwned" ] && [ ! -e "$H/pwned" ] && [ ! -e "$root/pwned" ] && [ ! -e "$tmp/cluster/pwned" ]' "nothing in a path or name ran: $(ls -d "$tmp"/pwned "$tmp"/cluster/pwned 2>/dev/null)"
# P: the pilot's outcomes, then a second submit decides and submits the rest, a third has nothing
poutcomes() { [ "$(ls "$tmp"/P/runs/*/outcome.txt 2>/dev/null | wc -l)" -ge "$1" ]; }
check 'until_true "poutcomes 6" 180' "(P) the pilot's tasks write their outcomes"
out=$("$colony" slurm submit "$psweep" --db "$tmp/P/colony.db" 2>&1)
check 'grep -q "collected 6 outcomes" <<<"$out" && grep -q "group effects.growth.spread=0.3: 6 seeds, 3 more jobs: cannot be met within 6 seeds" <<<"$out" && grep -q "submitted 6 jobs as array" <<<"$out"' \
  "(P) the second slurm submit collects the pilot, decides and submits the rest: $out"
check 'until_true "poutcomes 12" 180' "(P) the second array's tasks write their outcomes"
out=$("$colony" slurm submit "$psweep" --db "$tmp/P/colony.db" 2>&1)
check 'grep -q "nothing to submit" <<<"$out" && ! grep -q "precision group" <<<"$out"' "(P) a third slurm submit has nothing left: $out"
pjobs() { q "$1" "SELECT key || ' ' || status || ' ' || digest FROM jobs ORDER BY key; SELECT grp || ' ' || seeds FROM precision_groups ORDER BY grp"; }
arrays=$(q "$tmp/P/colony.db" "SELECT count(DISTINCT substr(slurm_job, 1, instr(slurm_job, '_') - 1)) FROM jobs")
check '[ -n "$(pjobs "$tmp/Pref/colony.db")" ] && [ "$(pjobs "$tmp/P/colony.db")" = "$(pjobs "$tmp/Pref/colony.db")" ] && [ "$arrays" = 2 ]' \
  "(P) the precision sweep ran as $arrays arrays and ends with the jobs and digests of colony run"
exit $fail
