# Scenario suite (envs.scenarios); episodes [start, stop) of 500.
name: circle_crossing
start: 0
stop: null
