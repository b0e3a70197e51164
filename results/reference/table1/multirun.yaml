hydra:
  run:
    dir: results/${name}/single/${job_dirname:${hydra.job.override_dirname}}
  sweep:
    dir: /work/main/results/reference/table1
    subdir: ${job_dirname:${hydra.job.override_dirname}}
  launcher:
    _target_: hydra._internal.core_plugins.basic_launcher.BasicLauncher
  sweeper:
    _target_: hydra._internal.core_plugins.basic_sweeper.BasicSweeper
    max_batch_size: null
    params:
      planner: sogudiff,sfm,orca,cadrl,lstm_rl,sarl,rgl,sicnav,sicnav_nonreactive,sicnav_np,mpc_cvmm,dsrnn,height,navistar
  help:
    app_name: ${hydra.job.name}
    header: '${hydra.help.app_name} is powered by Hydra.

      '
    footer: 'Powered by Hydra (https://hydra.cc)

      Use --hydra-help to view Hydra specific help

      '
    template: '${hydra.help.header}

      == Configuration groups ==

      Compose your configuration from those groups (group=option)


      $APP_CONFIG_GROUPS


      == Config ==

      Override anything in the config (foo.bar=value)


      $CONFIG


      ${hydra.help.footer}

      '
  hydra_help:
    template: 'Hydra (${hydra.runtime.version})

      See https://hydra.cc for more info.


      == Flags ==

      $FLAGS_HELP


      == Configuration groups ==

      Compose your configuration from those groups (For example, append hydra/job_logging=disabled
      to command line)


      $HYDRA_CONFIG_GROUPS


      Use ''--cfg hydra'' to Show the Hydra config.

      '
    hydra_help: ???
  hydra_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][HYDRA] %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
    root:
      level: INFO
      handlers:
      - console
    loggers:
      logging_example:
        level: DEBUG
    disable_existing_loggers: false
  job_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][%(name)s][%(levelname)s] - %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
      file:
        class: logging.FileHandler
        formatter: simple
        filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
    root:
      level: INFO
      handlers:
      - console
      - file
    disable_existing_loggers: false
  env: {}
  mode: MULTIRUN
  searchpath: []
  callbacks:
    report:
      _target_: bench.callbacks.ReportOnMultirunEnd
  output_subdir: .hydra
  overrides:
    hydra:
    - hydra.sweep.dir=/work/main/results/reference/table1
    - hydra.mode=MULTIRUN
    task:
    - experiment=table1
    - run.progress=false
  job:
    name: evaluate
    chdir: false
    override_dirname: ''
    id: ???
    num: ???
    config_name: evaluate
    env_set: {}
    env_copy: []
    config:
      override_dirname:
        kv_sep: '='
        item_sep: ','
        exclude_keys:
        - experiment
        - name
        - run.progress
        - run.report
        - run.flush_seconds
        - hydra/launcher
        - hydra.launcher.n_jobs
        - hydra.sweep.dir
        - hydra.run.dir
  runtime:
    version: 1.3.8
    version_base: '1.3'
    cwd: /work/main
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: conf
      schema: pkg
      provider: main
    - path: ''
      schema: structured
      provider: schema
    output_dir: ???
    choices:
      experiment: table1
      suite: random_crowd
      planner: orca
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: default
      hydra/hydra_logging: default
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: basic
      hydra/launcher: basic
      hydra/output: default
  verbose: false
name: table1
label: null
figure: null
env:
  dt: 0.25
  time_limit: 25.0
  robot_visible: false
  num_observed: 10
run:
  batch_size: 32
  seed: 0
  save_logs: false
  progress: false
  report: true
  flush_seconds: 2.0
planner:
  _target_: baselines.orca_planner.OrcaPlanner
  safety_inflation: 0.15
  neighbor_dist: 10.0
  max_neighbors: 10
  time_horizon: 2.0
  time_horizon_obst: 0.5
  radius_margin: 0.01
  v_pref: null
  pedestrian_max_speed: 1.0
  use_map: true
suite:
  name: random_crowd
  start: 0
  stop: null
  parts: 1
  part: 0
