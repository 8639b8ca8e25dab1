#!/usr/bin/env bash
# What a run costs, known before it runs: colony submit --dry-run prints the
# sweep's predicted totals (each job's with --list) and names the model's
# source; colony calibrate records a model, which then names itself; a
# damaged model row is named and passed over; colony slurm submit proposes
# --time from the prediction (a dry run, and a stub sbatch), uses it when none
# is given and warns below it. Results only, no timings.
# usage: cost.sh COLONY ROOT
set -u
colony=$(realpath "$1") root=$(realpath "$2")
. "$(dirname "$0")/lib.sh"
cd "$tmp" || exit 1
cat >tiny.yaml <<YAML
sweep: tiny
scene: $root/jobs/scenes/demo.yaml
set: {stop.coverage: 0.3}
axes:
  seed: {from: 1, to: 3}
YAML

# a database without a model: the built-in default, named
"$colony" submit tiny.yaml --dry-run --list --db none.db >dry.out 2>&1
check '[ $? -eq 0 ] && grep -q "^predicted for tiny: 3 jobs, [0-9.e+]* cell-steps, [0-9.e+-]* CPU-hours; longest job .* ([0-9a-f]\{16\})$" dry.out' "dry run without a database: totals: $(cat dry.out)"
check 'grep -q "a built-in default for an unmeasured machine: run colony calibrate" dry.out' "the default's source named"
check '[ "$(grep -c "^  [0-9a-f]\{16\}  steps [0-9.e+]*  peak cells [0-9]*  cell-steps [0-9.e+]*  wall " dry.out)" = 3 ] ' "--list: a line per job: $(cat dry.out)"
check '[ ! -e none.db ]' "a dry run writes no database"
"$colony" submit tiny.yaml --db c.db >/dev/null || fail=1
"$colony" submit tiny.yaml --dry-run --db c.db >dry2.out 2>&1
check 'grep -q "would add 0, 3 already existed" dry2.out && grep -q "^predicted for tiny: 3 jobs" dry2.out && grep -q "built-in default" dry2.out' "dry run on a database without a model: $(cat dry2.out)"

# calibrate writes a row with this host and its processor, and the dry run names it
"$colony" calibrate --seconds 2 --db c.db >cal.out 2>&1
check '[ $? -eq 0 ] && grep -q "cost model 1 recorded (calibrate on " cal.out' "calibrate records a model: $(cat cal.out)"
check '[ "$("$colony" query --db c.db --format csv "SELECT count(*) FROM cost_models WHERE source = '"'calibrate'"' AND host <> '"''"' AND cpu <> '"''"' AND json_valid(model)")" = "$(printf "count(*)\n1")" ]' "one row in cost_models"
"$colony" submit tiny.yaml --dry-run --db c.db >dry3.out 2>&1
check 'grep -q "cost model: colony calibrate on $(hostname) (.*) at 20[0-9-]*T[0-9:]*Z (cost_models row 1)" dry3.out' "the calibration named as the source: $(cat dry3.out)"

# a damaged row is named and passed over, to the next source
sqlite3 c.db "INSERT INTO cost_models(host, cpu, created, source, model) VALUES ('$(hostname)', 'x', '2999-01-01T00:00:00Z', 'calibrate', '{\"step_s\": -1}')" 2>/dev/null ||
    "$colony" query --db c.db "SELECT 1" >/dev/null # no sqlite3: the check below says so
"$colony" submit tiny.yaml --dry-run --db c.db >dry4.out 2>&1
check 'grep -q "cost model 2 of host .* is damaged and passed over: its model has no number .cell_step_s.\|step_s is not in" dry4.out && grep -q "(cost_models row 1)" dry4.out' "a damaged row named, the older one used: $(cat dry4.out)"
sqlite3 c.db "UPDATE cost_models SET model = 'not json' WHERE id = 1"
"$colony" submit tiny.yaml --dry-run --db c.db >dry5.out 2>&1
check 'grep -q "cost model 1 .* damaged and passed over: its model is not JSON" dry5.out && grep -q "built-in default" dry5.out' "every row damaged: the default: $(cat dry5.out)"

# calibrate's options
"$colony" calibrate --fit tiny --db c.db >/dev/null 2>&1; check '[ $? -eq 2 ]' "--fit without --predict refused"
"$colony" calibrate --seconds 0 --db c.db >/dev/null 2>&1; check '[ $? -eq 2 ]' "--seconds 0 refused"
"$colony" calibrate --from-jobs --db c.db >fj.out 2>&1 ; rc=$?
check '[ $rc -eq 1 ] && grep -q "no model fitted: 0 finished jobs" fj.out' "--from-jobs without finished jobs: $(cat fj.out)"
"$colony" run --db c.db --quiet || fail=1
"$colony" calibrate --from-jobs --db c.db >fj2.out 2>&1
check '[ $? -eq 0 ] && grep -q "recorded (jobs on " fj2.out' "--from-jobs on 3 finished jobs: $(cat fj2.out)"
"$colony" calibrate --fit tiny --predict tiny --db c.db >chk.out 2>&1
check '[ $? -eq 0 ] && grep -q "^wall time predicted/measured: median [0-9.]*, 90th percentile of |ratio - 1| [0-9.]*" chk.out && grep -q "^steps predicted/measured: median" chk.out' "the check's figures: $(tail -3 chk.out)"

# slurm: a proposed --time, used when none is given, a warning below it
cat >tinys.yaml <<YAML
sweep: tinys
scene: $root/jobs/scenes/demo.yaml
set: {stop.coverage: 0.3}
axes:
  seed: {from: 4, to: 6}
YAML
mkdir s && cd s && cp ../tinys.yaml . || exit 1
"$colony" slurm submit tinys.yaml --dry-run --db s.db >sd.out 2>&1
check 'grep -q "^# proposed --time=0:0[3-9]:00: the 95th percentile" sd.out && grep -q "^# no --time given: tinys uses the proposed --time=" sd.out' "slurm dry run proposes --time: $(grep "^# " sd.out)"
check 'grep -q "^#SBATCH --time=0:0[3-9]:00$" sd.out && grep -q "^# predicted for tinys: 3 jobs" sd.out' "the proposal is the script's --time"
"$colony" slurm submit tinys.yaml --dry-run --db s.db --time 1 >sd2.out 2>&1
check 'grep -q "warning: --time=1 for tinys is below the predicted --time=0:0[3-9]:00" sd2.out && grep -q "^#SBATCH --time=1$" sd2.out' "a --time below the prediction: warned, kept: $(grep warning sd2.out)"
mkdir bin
printf '#!/bin/sh\necho 4242\n' >bin/sbatch
printf '#!/bin/sh\n[ "$1 $2" = "show config" ] && { echo "MaxArraySize = 1001"; exit 0; }\nexit 1\n' >bin/scontrol
chmod +x bin/sbatch bin/scontrol
PATH="$PWD/bin:$PATH" "$colony" slurm submit tinys.yaml --db s.db >ss.out 2>&1
check '[ $? -eq 0 ] && grep -q "no --time given: tinys uses the proposed --time=" ss.out && grep -q "submitted 3 jobs as array 4242" ss.out' "a real submission (stub sbatch) uses the proposal: $(cat ss.out)"
check 'grep -q "^#SBATCH --time=0:0[3-9]:00$" runs/slurm/tinys-*.sh' "the written script has the proposed --time"
exit $fail
