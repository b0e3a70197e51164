# Recorded crowds (envs.scenarios.eth_ucy): 100 episodes from each of eth, hotel, univ, zara1, zara2;
# episodes [start, stop) of 500 (category = scene).
name: eth_ucy
mode: replay      # replay (recorded humans, non-reactive) | orca_seeded (ORCA agents seeded from the recording)
start: 0
stop: null
parts: 1          # split the range into this many interleaved jobs (suite.part = 0..parts-1)
part: 0
