# ORCA agents seeded from the recorded crowds (envs.scenarios.eth_ucy): 100 episodes from each of eth, hotel, univ, zara1, zara2;
# episodes [start, stop) of 500 (category = scene).
name: eth_ucy
mode: orca_seeded  # the pedestrians are ORCA agents seeded from the recording (suite.mode=replay: the replay suite)
start: 0
stop: null
parts: 1          # split the range into this many interleaved jobs (suite.part = 0..parts-1)
part: 0
