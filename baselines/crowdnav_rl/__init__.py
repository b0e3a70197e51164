"""The recurrent PPO baselines of Table I: DS-RNN, HEIGHT and NaviSTAR.

* :mod:`.tracking` - stable pedestrian slots from the distance-sorted observation (the
  per-pedestrian recurrent edges need one identity per slot);
* :mod:`.features` - observations to each network's input tensors;
* :mod:`.recurrent` - the actor-critic interface shared by the three networks (recurrent state,
  episode-start resets, Gaussian or categorical heads, orthogonal initialisation);
* :mod:`.dsrnn`, :mod:`.height`, :mod:`.navistar` - the networks;
* :mod:`.ppo` - one small recurrent PPO (GAE, clipped objective, recurrent mini-batches);
* :mod:`.crowds` - the training crowds (``random_crowd`` training seeds, the DS-RNN reward,
  holonomic actions tracked by the unicycle);
* :mod:`.imitation` - behaviour cloning from the ORCA robot (warm start);
* :mod:`.train` - the Hydra training app; :mod:`.planner` - the benchmark planner.
"""
