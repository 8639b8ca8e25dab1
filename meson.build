project('colony', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 0.63',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=release', 'b_ndebug=if-release', 'b_lto=true'])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', '-D_DEFAULT_SOURCE',
  '-DCL_VERSION="' + meson.project_version() + '"', language : 'c')
# fp-contract off: results must be bit-identical between builds and runs
add_project_arguments(cc.get_supported_arguments('-ffp-contract=off', '-fno-math-errno', '-Wno-psabi'), language : 'c')
# -Wno-psabi: core/lanes.h's vectors stay inside the program (no ABI between builds)
add_project_link_arguments(cc.get_supported_link_arguments('-Wno-psabi'), language : 'c')

m_dep = cc.find_library('m', required : true)
yaml_dep = dependency('yaml-0.1')
hdf5_dep = dependency('hdf5', language : 'c')
sqlite_dep = dependency('sqlite3')
# threads within one job (core/threads.h); without OpenMP every job runs on one thread
omp_dep = dependency('openmp', required : false)
threads_dep = dependency('threads')

# schemas/db.sql compiled in as a string, so the program and the file cannot drift
embed = executable('embed', 'tools/embed/embed.c', native : true)
db_schema_c = custom_target('db_schema', input : 'schemas/db.sql', output : 'db_schema.c',
  command : [embed, 'cl_db_schema_sql', '@INPUT@', '@OUTPUT@'])

inc = include_directories('src')

# one source per integrator: src/core/integrate_<name>.c for each line
# CL_INTEGRATOR(ID, "name", ...) of src/core/integrators.def
fs = import('fs')
integrate_sources = []
foreach line : fs.read('src/core/integrators.def').split('\n')
  if line.startswith('CL_INTEGRATOR(')
    integrate_sources += 'src/core/integrate_' + line.split('"')[1] + '.c'
  endif
endforeach

# Each layer is its own static library, one folder each; dependencies point one way:
#   cli -> runner -> jobdb, results, input, view -> base -> core
#   effects and analysis depend on core alone.
# Each storage and input layer holds at most one outside library: input
# libyaml, results HDF5, jobdb SQLite, view cairo; base none.
# input reads the effects' parts of the scene file (their keys and checks,
# effects/effects.def) from the effects library, which needs nothing of input.
core_lib = static_library('colony_core',
  'src/core/error.c', 'src/core/rng.c', 'src/core/sha256.c', 'src/core/cells.c',
  'src/core/segment.c', 'src/core/hertz.c', 'src/core/neighbour.c', 'src/core/surface.c',
  'src/core/scene.c', 'src/core/forecast.c', 'src/core/forecast_cost.c', 'src/core/sim.c', 'src/core/initial.c', 'src/core/threads.c',
  'src/core/stages.c', 'src/core/guards.c', 'src/core/contact_operator.c', 'src/core/fastest_mode.c', 'src/core/integrator.c', 'src/core/integrator_kit.c',
  integrate_sources,
  dependencies : [m_dep, omp_dep])
core_dep = declare_dependency(link_with : core_lib, dependencies : [m_dep, omp_dep], include_directories : inc)

subdir('src/effects') # effects_src, from effects.def
effects_lib = static_library('colony_effects', effects_src, dependencies : core_dep)
effects_dep = declare_dependency(link_with : effects_lib, dependencies : core_dep)

analysis_lib = static_library('colony_analysis',
  'src/analysis/growth_rate.c', 'src/analysis/welford.c', 'src/analysis/theory.c', 'src/analysis/frame.c', 'src/analysis/derived.c',
  'src/analysis/density_rate.c', 'src/analysis/defect_mesh.c', 'src/analysis/defects.c', 'src/analysis/precision.c',
  dependencies : core_dep)
analysis_dep = declare_dependency(link_with : analysis_lib, dependencies : core_dep)

# base: strings, files written whole, the fault layer's counter, run directories' paths and owner
base_lib = static_library('colony_base', 'src/base/strbuf.c', 'src/base/fsutil.c', 'src/base/fault.c',
  'src/base/textsafe.c', 'src/base/peak_memory.c', 'src/base/json_text.c', 'src/base/runpath.c', 'src/base/names.c', 'src/base/shquote.c', 'src/base/runs_owner.c', 'src/base/workfile.c', 'src/base/rundir.c',
  dependencies : core_dep)
base_dep = declare_dependency(link_with : base_lib, dependencies : core_dep)

# input: YAML scene and sweep files, units, the scene's schema and canonical JSON (libyaml)
input_lib = static_library('colony_input',
  'src/input/ytree.c', 'src/input/units.c', 'src/input/scene_schema.c', 'src/input/scene_yaml.c',
  'src/input/scene_json.c', 'src/input/scene_jsonschema.c', 'src/input/scene_stops.c', 'src/input/sweep.c', 'src/input/sweep_precision.c', 'src/input/sweep_slurm.c',
  dependencies : [base_dep, effects_dep, yaml_dep])
input_dep = declare_dependency(link_with : input_lib, dependencies : [base_dep, effects_dep, yaml_dep])

# results: the HDF5 result and checkpoint files, the only code that knows their layout
results_lib = static_library('colony_results',
  'src/results/h5util.c', 'src/results/lookup3.c', 'src/results/result_h5.c', 'src/results/result_checkpoint.c', 'src/results/result_read.c',
  'src/results/result_frames.c',
  dependencies : [base_dep, hdf5_dep])
results_dep = declare_dependency(link_with : results_lib, dependencies : [base_dep, hdf5_dep])

# jobdb: the job database (SQLite): jobs, leases, outcome files and their import, ensembles
jobdb_lib = static_library('colony_jobdb',
  'src/jobdb/db.c', 'src/jobdb/db_fault.c', 'src/jobdb/db_paths.c', db_schema_c, 'src/jobdb/outcome.c', 'src/jobdb/outcome_check.c', 'src/jobdb/jobs.c',
  'src/jobdb/jobs_submit.c', 'src/jobdb/jobs_lease.c', 'src/jobdb/jobs_results.c', 'src/jobdb/jobs_collect.c',
  'src/jobdb/jobs_stats.c', 'src/jobdb/jobs_ensembles.c', 'src/jobdb/jobs_query.c', 'src/jobdb/jobs_report.c', 'src/jobdb/sweep_progress.c', 'src/jobdb/jobs_cost.c',
  'src/jobdb/run_dirs.c', 'src/jobdb/jobs_precision.c',
  dependencies : [base_dep, sqlite_dep, threads_dep])
jobdb_dep = declare_dependency(link_with : jobdb_lib, dependencies : [base_dep, sqlite_dep, threads_dep])

# view: what people look at: export for other tools, pictures (cairo) and movies
cairo_dep = dependency('cairo')
view_lib = static_library('colony_view', 'src/view/export.c', 'src/view/export_vtk.c', 'src/view/export_xdmf.c',
  'src/view/export_xyz.c', 'src/view/export_lammps.c', 'src/view/render.c', 'src/view/movie.c', 'src/view/frame_defects.c', dependencies : [results_dep, cairo_dep])
view_dep = declare_dependency(link_with : view_lib, dependencies : [results_dep, cairo_dep])

# the report page's files, compiled into the program (colony report writes them out)
report_page_c = []
foreach f : [['cl_report_index_html', 'index.html'], ['cl_report_report_js', 'report.js'],
             ['cl_report_report_css', 'report.css'], ['cl_report_uplot_js', 'vendor/uPlot.iife.min.js'],
             ['cl_report_uplot_css', 'vendor/uPlot.min.css'], ['cl_report_uplot_license', 'vendor/LICENSE']]
  report_page_c += custom_target(f[0], input : 'src/view/report/' + f[1], output : f[0] + '.c',
    command : [embed, f[0], '@INPUT@', '@OUTPUT@'])
endforeach

runner_lib = static_library('colony_runner', 'src/runner/run_scene.c', 'src/runner/submit.c', 'src/runner/worker.c', 'src/runner/aggregate.c',
  'src/runner/slurm.c', 'src/runner/slurm_task.c', 'src/runner/collect.c', 'src/runner/collect_checks.c', 'src/runner/precision.c', 'src/runner/slurm_submit.c',
  'src/runner/pool.c', 'src/runner/stop.c', 'src/runner/stall.c', 'src/runner/report.c', 'src/runner/report_run.c',
  'src/runner/report_science.c', 'src/runner/cost.c', 'src/runner/cost_check.c', report_page_c,
  dependencies : [input_dep, results_dep, jobdb_dep, effects_dep, analysis_dep, view_dep])
runner_dep = declare_dependency(link_with : runner_lib, dependencies : [input_dep, results_dep, jobdb_dep, effects_dep, analysis_dep, view_dep])

colony = executable('colony',
  'src/cli/main.c', 'src/cli/options.c', 'src/cli/cmd_simulate.c', 'src/cli/cmd_schema.c', 'src/cli/cmd_growth.c',
  'src/cli/cmd_inspect.c', 'src/cli/cmd_theory.c', 'src/cli/cmd_submit.c', 'src/cli/cmd_run.c', 'src/cli/cmd_status.c',
  'src/cli/cmd_query.c', 'src/cli/cmd_aggregate.c', 'src/cli/cmd_report.c', 'src/cli/cmd_scene.c',
  'src/cli/cmd_export.c', 'src/cli/cmd_render.c', 'src/cli/cmd_slurm.c', 'src/cli/cmd_slurm_status.c', 'src/cli/cmd_collect.c', 'src/cli/cmd_calibrate.c',
  dependencies : [runner_dep, view_dep], install : true)

subdir('tests')
