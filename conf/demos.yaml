# python -m planners.sogudiff.data.demos  (one job = one shard; sweep shard=... for the whole data set)
out_dir: data/demos/single_axis
arm: single_axis          # single_axis (released model's labels) | joint (ablation)
source: training          # training (the paper's stream) | training_encounters | crossing_encounters | group_encounters (axis supplements)
axes: [prox, pass, yield, group]   # single_axis arm: the axis of each styled draw, uniform over these
shard: 0
scenes_per_shard: 250     # source scenes [first_scene + shard*scenes_per_shard, ...)
first_scene: 0
styles_per_scene: 6       # neutral + 5 draws of the arm
corner_prob: 0.2          # joint arm: probability of a (+-1)^4 corner style
budget: default           # planners.sogudiff.expert.sampling.BUDGETS key: default | paper
seed: 0
progress: true

hydra:
  run:
    dir: ${out_dir}/.hydra_runs/shard_${shard}
  sweep:
    dir: ${out_dir}/.hydra_runs
    subdir: shard_${shard}
  job:
    chdir: false
