# python -m baselines.value_rl.train model=sarl   (CADRL / LSTM-RL / SARL / RGL; baselines-facts 2.4)
# Writes <out_dir>/log.csv, best.pt (the network shipped), state.pt + replay.npz (resume: rerun the command).
model: sarl              # cadrl | lstm_rl | sarl | rgl
optimizer: adam          # adam (RGL's choice; every shipped checkpoint) | sgd (CrowdNav's CADRL/LSTM-RL/SARL: momentum 0.9, il.lr 0.01)
seed: 17
threads: 1
out_dir: outputs/value_rl/${model}
export_to: null          # also copy best.pt here (e.g. baselines/value_rl/checkpoints/${model}.pt)
train_seed: 100000       # random_crowd-distribution seeds train_seed + k (the comparison set is 1010-1509)
val_seed: 90000
val_episodes: 100
val_every: 500
save_every: 100
env:
  dt: 0.25
  time_limit: 25.0
policy:                  # stored in the checkpoint; the planner reads it from there
  gamma: 0.9             # per step gamma ** (dt * v_pref)
  v_pref: 1.0
  speed_samples: 5       # 1 stop + 5 speeds x 16 heading changes = CrowdNav's 81 unicycle actions
  rotation_samples: 16
  max_rotation: 0.7853981633974483   # pi / 4 per step
  slots: 10              # pedestrians read per step (the environment observes the 10 nearest)
il:                      # imitation of the ORCA robot (CrowdNav: 3000 episodes, 50 epochs)
  episodes: 1000
  safety_inflation: 0.15
  epochs: 30
  lr: 0.001              # CrowdNav's SGD: 0.01
  batch_size: 100
rl:                      # deep V-learning (CrowdNav: 10000 episodes, 100 batches each, epsilon over 4000)
  episodes: 3000
  train_batches: 50
  batch_size: 100
  lr: 0.001
  capacity: 100000
  epsilon_start: 0.5
  epsilon_end: 0.1
  epsilon_decay: 1200
  target_update: 50
hydra:
  run:
    dir: ${out_dir}/.hydra
  job:
    chdir: false
  output_subdir: null
