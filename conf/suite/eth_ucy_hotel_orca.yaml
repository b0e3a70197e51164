# ORCA agents seeded from the recorded crowd (envs.scenarios.eth_ucy): scene hotel of ETH/UCY; episodes [start, stop) of 100.
name: eth_ucy_hotel
mode: orca_seeded  # the pedestrians are ORCA agents seeded from the recording (suite.mode=replay: the replay suite)
start: 0
stop: null
parts: 1          # split the range into this many interleaved jobs (suite.part = 0..parts-1)
part: 0
