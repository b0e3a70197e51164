# Four small scenes to copy from (format: docs/scenes.md).  Run them with
#   python -m bench.evaluate planner=orca suite=yaml:docs/examples/scenes.yaml
defaults:                      # merged into every scene; a scene's own keys win
  robot: {speed: 0.0, radius: 0.25}

scenes:
  - name: head_on              # one pedestrian walking straight at the robot
    category: passing
    robot:
      start: [0.0, 0.0, 0.0]   # x, y, heading (rad)
      goal: [8.0, 0.0]
    pedestrians:
      - position: [7.0, 0.0]
        velocity: [-0.8, 0.0]
        goal: [-3.0, 0.0]

  - name: crossing             # one pedestrian crossing the robot's way from its right
    category: yield
    seed: 11
    robot:
      start: [0.0, 0.0, 0.0]
      goal: [8.0, 0.0]
    pedestrians:
      - position: [4.0, -4.0]
        velocity: [0.0, 0.8]   # no goal given: it walks on for 30 s, to [4.0, 20.0]

  - name: group                # a walking pair (same group id) coming towards the robot
    category: group
    robot:
      start: [0.0, 0.0, 0.0]
      goal: [8.0, 0.0]
    pedestrians:
      - {position: [7.0, 0.4], velocity: [-0.6, 0.0], goal: [-3.0, 0.4], group: 0}
      - {position: [7.0, -0.4], velocity: [-0.6, 0.0], goal: [-3.0, -0.4], group: 0}

  - name: corridor_pillar      # a 3 m wide corridor narrowed by a pillar, and a person standing
    category: corridor
    robot:
      start: [0.0, 0.0, 0.0]
      goal: [8.0, 0.0]
    pedestrians:
      - position: [6.5, -1.0]  # standing: no velocity, its goal is its position
    map:
      resolution: 0.5          # 0.5 m cells
      origin: [-1.0, -2.0]     # lower-left corner of the grid: x in [-1, 10), y in [-2, 2)
      rows:                    # the first line is the top row (y in [1.5, 2.0)); '#' is a wall
        - "######################"
        - ".........##..........."
        - ".........##..........."
        - "......................"
        - "......................"
        - "......................"
        - "......................"
        - "######################"
    meta: {source: docs/examples}
