name: geometric_fig4
start: 0
stop: null
parts: 1          # split the range into this many interleaved jobs (suite.part = 0..parts-1)
part: 0
