# The unbounded training distribution; pick an explicit range.
name: training
start: 0
stop: 100
parts: 1          # split the range into this many interleaved jobs (suite.part = 0..parts-1)
part: 0
