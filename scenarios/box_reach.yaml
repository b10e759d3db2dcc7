# Seed Fig. 4.5(c) and (e): Bill walks to the table, reaches for box1 by its two
# handles (the eyes go to the grips first, seed 4.2.2), then moves box1 to the
# table's centre, the eyes on the table centre. A warning lamp on a machine is
# monitored throughout, more often once it turns red.
ava: 1
settings:
  frame_rate: 30
  duration: 10
  seed: 3
world:
  figures:
    - name: floor
      shape: plane
      size: [20, 20]
      position: [0, 0, 0]
      color: [0.70, 0.70, 0.68]
    - name: table
      shape: box
      size: [1.6, 0.6, 0.75]
      position: [0, 1.4, 0]
      color: [0.55, 0.35, 0.18]
      sites:
        center: [0, 0, 0.75]
    - name: box1
      shape: box
      size: [0.3, 0.25, 0.25]
      position: [-0.35, 1.25, 0.75]
      color: [0.85, 0.60, 0.30]
      sites:
        left_handle: [-0.15, 0, 0.2]
        right_handle: [0.15, 0, 0.2]
    - name: machine
      shape: box
      size: [1.0, 0.8, 1.6]
      position: [2.6, 1.9, 0]
      color: [0.30, 0.35, 0.40]
      obstacle: true
      sites:
        lamp: [0, -0.41, 1.4]
      states:
        schedule: [[0, green], [5, red]]
    - name: wall
      shape: box
      size: [12, 0.2, 3]
      position: [0, 3.5, 0]
      color: [0.85, 0.85, 0.80]
      obstacle: true
    - name: poster
      shape: box
      size: [0.8, 0.02, 1.0]
      position: [-1.8, 3.38, 1.2]
      color: [0.90, 0.10, 0.45]
agents:
  - name: bill
    position: [0.3, -3]
    heading: 0
    walk_speed: 1.2
    distractibility: 0.2
    confidence: 0.3
    seed: 11
requests:
  - agent: bill
    action: walkto
    goal: table
  - agent: bill
    action: monitor
    object: machine
    sites: [lamp]
    limit: 'state(machine) == "red"'
    threshold: 120
    limit_threshold: 40
    mode: parallel
  # Fig. 4.5(c)
  - agent: bill
    action: reach
    object: box1
    sites: [left_handle, right_handle]
  # Fig. 4.5(e)
  - agent: bill
    action: reach
    object: box1
    goal: table
    sites: [table.center]
