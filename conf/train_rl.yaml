# python -m baselines.crowdnav_rl.train rl_network=dsrnn   (DS-RNN | height | navistar; recurrent PPO)
# Writes <out_dir>/train.csv, val.csv, val_curve.png, bc.csv, best.pt (the network shipped) and state.pt
# (resume: rerun the same command).
defaults:
  - rl_network: dsrnn
  - _self_
seed: 7
threads: 1               # torch threads: keep 1 per process
out_dir: outputs/crowdnav_rl/${rl_network.name}
export_to: null          # also copy best.pt here at the end (e.g. baselines/crowdnav_rl/checkpoints/dsrnn.pt)
train_seed: 200000       # random_crowd-distribution seeds train_seed + k (the comparison set is 1010-1509)
val_seed: 90000          # held-out validation seeds val_seed + k
val_episodes: 300        # SR's standard error about 2.5 points; a resume with another count rescores best.pt first
val_every: 50000         # environment steps between validations
checkpoint_minutes: 5    # state.pt every this many minutes
log_every: 5             # updates between train.csv rows
total_steps: 3000000
num_envs: 16
rollout_steps: 30        # steps per environment per update (DS-RNN: 30)
lr: 1.0e-4               # DS-RNN: 4e-5 (a larger rate is a documented deviation); may change on a resume
critic_warmup_updates: 20
init_from: null          # a checkpoint (best.pt, a shipped network) to start from instead of the warm start
init_log_std: -1.0       # the Gaussian's log-std after the warm start (DS-RNN starts at 0); null keeps it
v_pref: 1.0
goal_frame: true         # the robot node carries the goal as an offset from the robot (originals: absolute goal)
slots: 10                # pedestrian slots (the environment observes the 10 nearest)
env:
  dt: 0.25
  time_limit: 25.0
ppo:                     # DS-RNN's PPO
  gamma: 0.99
  lam: 0.95
  clip: 0.2
  epochs: 5
  minibatches: 2
  value_coef: 0.5
  entropy_coef: 0.0
  max_grad_norm: 0.5
bc:                      # behaviour cloning from the ORCA robot (0 episodes: no warm start)
  episodes: 600
  epochs: 20
  batch_episodes: 8
  noise_std: 0.3         # DART: the expert executes its velocity plus this noise (m/s), labels stay clean
  lr: 1.0e-3
  safety_inflation: 0.15
  seed_offset: 10000000  # demonstration seeds train_seed + seed_offset + k
  dagger_rounds: 4       # rounds of: run the network, label its states with ORCA's velocity, clone again
  dagger_episodes: 200
  dagger_epochs: 4
hydra:
  run:
    dir: ${out_dir}/.hydra
  job:
    chdir: false
  output_subdir: null
