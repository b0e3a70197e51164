# Root config of `python -m bench.evaluate` (one job = one planner on one suite range).
defaults:
  - _self_
  - planner: orca
  - suite: random_crowd
  - experiment: null

name: default          # results go to results/<name>/...
label: null            # display label of the planner's rows (default: planner name + style)
figure: null           # fig_sweep / fig_compose presets: which trajectory figure to draw after the sweep

env:                   # envs.simulator.SimConfig
  dt: 0.25
  time_limit: 25.0     # timeout at time_limit - 1 = 24 s (CrowdNav)
  robot_visible: false # pedestrians ignore the robot (CrowdNav's invisible-robot test)
  num_observed: 10

run:
  batch_size: 32       # episodes in lockstep for planners with act_batch
  seed: 0              # base seed; each episode's planner seed derives from it and the scene index
  save_logs: false     # also write per-episode EpisodeLogs (npz) under <job>/logs/ for figures
  progress: true
  report: true         # aggregate the sweep with bench.report after a multirun
  flush_seconds: 2.0   # rewrite episodes.parquet at most this often (and at the end)

hydra:
  # job_dirname (bench.evaluate) keeps the override names, except that suite.name=yaml:<path> becomes yaml:<file stem>
  run:
    dir: results/${name}/single/${job_dirname:${hydra.job.override_dirname}}
  sweep:
    dir: results/${name}
    subdir: ${job_dirname:${hydra.job.override_dirname}}
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [experiment, name, run.progress, run.report, run.flush_seconds, hydra/launcher,
                       hydra.launcher.n_jobs, hydra.sweep.dir, hydra.run.dir]
  callbacks:
    report:
      _target_: bench.callbacks.ReportOnMultirunEnd
