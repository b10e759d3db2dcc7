# A walk in the park (seed 4.2.1, 4.2.7, 4.3.2): Bill walks to a bench across a
# lawn with toys to avoid (attended only within 1 m), over a patch of slippery
# wet grass (he glances at the ground more often there). A dog runs about and
# Jane jogs across his path: both move in his periphery.
ava: 1
settings:
  frame_rate: 30
  duration: 20
  seed: 9
world:
  bounds: [[-25, -25], [25, 25]]
  figures:
    - name: lawn
      shape: plane
      size: [50, 50]
      position: [0, 0, 0]
      color: [0.30, 0.55, 0.25]
    - name: bench
      shape: box
      size: [1.8, 0.6, 0.5]
      position: [12, 0, 0]
      color: [0.45, 0.30, 0.20]
    - name: toy_ball
      shape: sphere
      radius: 0.15
      position: [-4, 0.3, 0.15]
      color: [0.95, 0.10, 0.10]
    - name: toy_truck
      shape: box
      size: [0.4, 0.25, 0.25]
      position: [2, -0.2, 0]
      color: [0.95, 0.85, 0.10]
    - name: doll
      shape: cylinder
      radius: 0.1
      height: 0.4
      position: [7, 0.35, 0]
      color: [0.95, 0.60, 0.75]
    - name: fountain
      shape: cylinder
      radius: 1.5
      height: 1.0
      position: [-1, 6, 0]
      color: [0.75, 0.75, 0.80]
      obstacle: true
    - name: tree
      shape: cylinder
      radius: 0.5
      height: 5
      position: [5, -6, 0]
      color: [0.35, 0.25, 0.15]
      obstacle: true
    - name: dog
      shape: box
      size: [0.3, 0.8, 0.6]
      color: [0.55, 0.40, 0.25]
      motion:
        waypoints:
          - { t: 0, position: [-6, 8, 0] }
          - { t: 4, position: [4, 9, 0] }
          - { t: 7, position: [6, 3, 0] }
          - { t: 11, position: [-5, 4, 0] }
          - { t: 14, position: [-6, 8, 0] }
        loop: true
  regions:
    - name: wet_grass
      box: [[-2, -3], [5, 3]]
  terrain:
    - name: wet
      kind: slippery
      region: wet_grass
agents:
  - name: bill
    position: [-12, 0]
    heading: -90
    walk_speed: 1.2
    distractibility: 0.3
    seed: 31
  - name: jane
    position: [3, -15]
    heading: 0
    walk_speed: 2.6
    distractibility: 0.1
    seed: 32
    color: [0.8, 0.2, 0.6]
requests:
  - agent: bill
    action: walk
    goal: bench
    avoid: [toy_ball, toy_truck, doll]
  - agent: jane
    action: walk
    goal: [3, 15]
