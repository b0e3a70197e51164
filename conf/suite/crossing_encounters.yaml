# Crossers on the robot's way to a goal ahead (unbounded, like training); pick an explicit range.
name: crossing_encounters
start: 0
stop: 100
parts: 1          # split the range into this many interleaved jobs (suite.part = 0..parts-1)
part: 0
