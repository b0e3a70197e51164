"""CrowdNav's value-network baselines: CADRL, LSTM-RL, SARL and RGL.

* :mod:`.state` - the rotated (goal-aligned) joint state of section 2.1 and the
  one-step lookahead of section 2.3 (robot kinematics with the environment's limits,
  constant-velocity pedestrians, the CrowdNav reward);
* :mod:`.networks` - the four value networks of section 2.2;
* :mod:`.planner` - :class:`ValueNetworkPlanner`, the argmax over CrowdNav's 81
  unicycle actions of ``r + gamma^(dt v_pref) V(s')``;
* :mod:`.train` - imitation learning from the ORCA robot, then deep V-learning
  (section 2.4), as a Hydra app writing checkpoints that carry their own config.
"""
