# Unit tests are found by convention: every tests/unit/test_NAME.c is a
# program that checks many things and exits non-zero on any failure. It is
# linked with the runner (and so every layer below it) and runs in the suite
# 'unit', unless it is named in one of the lists below. A file added after
# the build was configured is caught by the test unit_tests_listed.
bash = find_program('bash')
unit_sources = run_command('sh', '-c', 'cd ' + meson.current_source_dir() / 'unit' + ' && ls test_*.c',
                           check : true).stdout().strip().split('\n')
unit_core_only = ['test_core_primitives', 'test_contact_geometry'] # the core alone
unit_view = ['test_viewers'] # export and render
unit_physics = ['test_sphere_colony', 'test_integrators', 'test_growth_rate'] # real colonies: slower, release build only
unit_env = {
  # the check before HDF5 opens a file; HDF5 1.10 itself loses memory when it fails
  # on a damaged object header (a leak with a frame in libhdf5 only is suppressed)
  'test_h5check' : ['LSAN_OPTIONS=suppressions=' + meson.current_source_dir() / 'fuzz/lsan-hdf5.supp'],
  # threads within one simulation; passive waits: the test runs more threads than
  # this machine may have free cores
  'test_threads' : ['OMP_WAIT_POLICY=passive'],
}
unit_names = []
foreach f : unit_sources
  t = f.replace('.c', '')
  unit_names += t
  srcs = ['unit/' + f]
  deps = runner_dep
  if unit_core_only.contains(t)
    deps = core_dep
  elif unit_view.contains(t)
    deps = view_dep
  elif t == 'test_options' # the option parser of the CLI, with the units it reads
    srcs += '../src/cli/options.c'
    deps = input_dep
  endif
  test(t, executable(t, srcs, dependencies : deps, include_directories : inc),
       suite : unit_physics.contains(t) ? 'physics' : 'unit', timeout : 900,
       env : unit_env.get(t, []))
endforeach
test('unit_tests_listed', bash, args : [files('cli/unit_listed.sh'), meson.current_source_dir() / 'unit', ' '.join(unit_names)],
     suite : 'unit')

# CLI tests
python3 = find_program('/usr/bin/python3')
foreach f : run_command('sh', '-c', 'ls ' + meson.current_source_dir() / 'scenes/bad/*.yaml', check : true).stdout().strip().split('\n')
  name = f.split('/')[-1].replace('.yaml', '')
  test('bad_scene_' + name, bash, args : [files('cli/bad_scene.sh'), colony, f], suite : 'cli',
       workdir : meson.current_source_dir() / '..')
endforeach
test('simulate', bash, args : [files('cli/simulate.sh'), colony, meson.project_source_root() / 'jobs/scenes'], suite : 'cli', timeout : 300)
test('inspect', bash, args : [files('cli/inspect.sh'), colony, meson.project_source_root() / 'jobs/scenes'], suite : 'cli', timeout : 300)
test('defects', bash, args : [files('cli/defects.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('cost', bash, args : [files('cli/cost.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('sweeps', bash, args : [files('cli/sweeps.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('precision', bash, args : [files('cli/precision.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('sweep_members', bash, args : [files('cli/sweep_members.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 120)
test('concurrency', bash, args : [files('cli/concurrency.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('stall', bash, args : [files('cli/stall.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('resume', bash, args : [files('cli/resume.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 600, is_parallel : false)
test('scene_keys', bash, args : [files('cli/scene_keys.sh'), colony, meson.project_source_root()], suite : 'cli')
test('schema', bash, args : [files('cli/schema.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('figures', bash, args : [files('cli/figures.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 600)
test('viewers', bash, args : [files('cli/viewers.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 600)
test('python_docs', bash, args : [files('cli/python_docs.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 600)
test('options', bash, args : [files('cli/options.sh'), colony], suite : 'cli')
test('doc_paths', bash, args : [files('cli/doc_paths.sh'), meson.project_source_root()], suite : 'cli')
test('report', bash, args : [files('cli/report.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('report_browser', bash, args : [files('cli/report_browser.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 400)
test('progress', bash, args : [files('cli/progress.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
# Slurm: a private cluster (munged, slurmctld, slurmd) under a temporary directory; fails if it cannot start
test('slurm', bash, args : [files('slurm/slurm.sh'), colony, meson.project_source_root()], suite : 'slurm', timeout : 400, is_parallel : false)
test('hostile', bash, args : [files('cli/hostile.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('planted', bash, args : [files('cli/planted.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('outcome_trust', bash, args : [files('cli/outcome_trust.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 120)
test('bench_summary', bash, args : [files('cli/bench_summary.sh'), colony, meson.project_source_root()], suite : 'cli')
test('help_examples', bash, args : [files('cli/help_examples.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('theory_from', bash, args : [files('cli/theory_from.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)
test('sweep_errors', bash, args : [files('cli/sweep_errors.sh'), colony, meson.project_source_root()], suite : 'cli')
test('query_safety', bash, args : [files('cli/query_safety.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 120)
test('h5format', bash, args : [files('cli/h5format.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 300)

# Fuzz harnesses (tests/fuzz/fuzz_*.c): each replays its regression inputs
# (every input that ever crashed it) through replay.c's main(), in any build;
# with -Dfuzz=true (clang) each is also a libFuzzer program, run by tools/fuzz.
# The result harness also replays tests/fuzz/hdf5/, the files that crashed
# HDF5 itself, which colony now refuses before HDF5 reads them.
foreach h : ['scene', 'sweep', 'set', 'units', 'result', 'outcome']
  src = 'fuzz/fuzz_' + h + '.c'
  deps = h == 'result' ? [runner_dep, view_dep] : [runner_dep] # result: the frames' reader too
  replay = executable('replay_' + h, src, 'fuzz/replay.c', dependencies : deps, include_directories : inc)
  test('fuzz_regress_' + h, replay,
       args : [meson.current_source_dir() / 'fuzz/regress' / h], suite : 'fuzz', workdir : meson.project_source_root(), timeout : 300)
  if h == 'result'
    test('fuzz_hdf5_result', replay, args : [meson.current_source_dir() / 'fuzz/hdf5'], suite : 'fuzz',
         workdir : meson.project_source_root(), timeout : 300)
    # well-formed files with one object of the wrong shape or type, made from
    # a result and a checkpoint that colony writes (tests/fuzz/shapes.py)
    test('fuzz_shapes_result', python3, args : [files('fuzz/shapes.py'), colony, replay, meson.project_source_root()],
         suite : 'fuzz', timeout : 600)
  endif
  if get_option('fuzz')
    executable('fuzz_' + h, src, dependencies : deps, include_directories : inc,
               c_args : '-fsanitize=fuzzer', link_args : '-fsanitize=fuzzer')
  endif
endforeach
test('checksum', bash, args : [files('cli/checksum.sh'), colony, meson.project_source_root() / 'jobs/scenes'], suite : 'cli', timeout : 300)
test('faults', bash, args : [files('cli/faults.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 900)
test('kill', bash, args : [files('cli/kill.sh'), colony, meson.project_source_root()], suite : 'cli', timeout : 600)
