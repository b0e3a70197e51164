# Recorded crowd (envs.scenarios.eth_ucy): scene zara1 of ETH/UCY; episodes [start, stop) of 100.
name: eth_ucy_zara1
mode: replay      # replay (recorded humans, non-reactive) | orca_seeded (ORCA agents seeded from the recording)
start: 0
stop: null
parts: 1          # split the range into this many interleaved jobs (suite.part = 0..parts-1)
part: 0
