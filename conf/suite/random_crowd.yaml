# Scenario suite (envs.scenarios); episodes [start, stop) of 500.
name: random_crowd
start: 0
stop: null
parts: 1          # split the range into this many interleaved jobs (suite.part = 0..parts-1)
part: 0
