# Scenario suite (envs.scenarios); episodes [start, stop) of 500.
name: random_crowd
start: 0
stop: null
