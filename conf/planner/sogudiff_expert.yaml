# The online expert (paper ablation): the sampling expert replanned every step.
_target_: planners.sogudiff.expert.online_expert.OnlineExpertPlanner
style: {prox: 0.0, pass: 0.0, yield: 0.0, group: 0.0}
budget: default
seed: 0
use_projection: true
