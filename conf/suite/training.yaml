# The unbounded training distribution; pick an explicit range.
name: training
start: 0
stop: 100
