# Scenario suite (envs.scenarios); episodes [start, stop) of 100.
name: geometric_100
start: 0
stop: null
