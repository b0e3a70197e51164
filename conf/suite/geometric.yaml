# Scenario suite (envs.scenarios); episodes [start, stop) of 500.
name: geometric
start: 0
stop: null
