hydra:
  run:
    dir: results/${name}/single/${job_dirname:${hydra.job.override_dirname}}
  sweep:
    dir: /work/main/results/reference/table2_gated
    subdir: ${job_dirname:${hydra.job.override_dirname}}
  launcher:
    _target_: hydra_plugins.hydra_joblib_launcher.joblib_launcher.JoblibLauncher
    n_jobs: -1
    backend: null
    prefer: processes
    require: null
    verbose: 0
    timeout: null
    pre_dispatch: 2*n_jobs
    batch_size: auto
    temp_folder: null
    max_nbytes: null
    mmap_mode: r
  sweeper:
    _target_: hydra._internal.core_plugins.basic_sweeper.BasicSweeper
    max_batch_size: null
    params:
      planner.style: '{prox:0,pass:0,yield:0,group:0},{prox:-1,pass:0,yield:0,group:0},{prox:-0.5,pass:0,yield:0,group:0},{prox:0.5,pass:0,yield:0,group:0},{prox:1,pass:0,yield:0,group:0},{prox:0,pass:-1,yield:0,group:0},{prox:0,pass:-0.5,yield:0,group:0},{prox:0,pass:0.5,yield:0,group:0},{prox:0,pass:1,yield:0,group:0},{prox:0,pass:0,yield:-1,group:0},{prox:0,pass:0,yield:-0.5,group:0},{prox:0,pass:0,yield:0.5,group:0},{prox:0,pass:0,yield:1,group:0},{prox:0,pass:0,yield:0,group:-1},{prox:0,pass:0,yield:0,group:-0.5},{prox:0,pass:0,yield:0,group:0.5},{prox:0,pass:0,yield:0,group:1}'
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
    - hydra/launcher=joblib
    - hydra.sweep.dir=/work/main/results/reference/table2_gated
    - hydra.mode=MULTIRUN
    task:
    - planner.style={prox:0,pass:0,yield:1,group:0}
    - experiment=table2_single_axis
    - suite=geometric
    - planner=sogudiff_gated
    - planner.threads=1
    - run.progress=False
  job:
    name: evaluate
    chdir: false
    override_dirname: planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric
    id: evaluate_12
    num: 12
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
    output_dir: /work/main/results/reference/table2_gated/planner.style={prox:0,pass:0,yield:1,group:0},planner.threads=1,planner=sogudiff_gated,suite=geometric
    choices:
      experiment: table2_single_axis
      suite: geometric
      planner: sogudiff_gated
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: default
      hydra/hydra_logging: default
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: basic
      hydra/launcher: joblib
      hydra/output: default
  verbose: false
