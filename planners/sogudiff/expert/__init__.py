"""The demonstration expert: the social cost and the goal field (cost), the sampling expert (sampling) and the
expert run online as a planner (online_expert)."""
