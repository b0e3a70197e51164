# Head-on and overtaking encounters with an open passing side (unbounded, like training); pick an explicit range.
name: training_encounters
start: 0
stop: 100
parts: 1          # split the range into this many interleaved jobs (suite.part = 0..parts-1)
part: 0
