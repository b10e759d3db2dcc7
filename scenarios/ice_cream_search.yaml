# Seed Fig. 4.5(d): Monica searches for the ice-cream truck, parked behind her
# left shoulder where she cannot see it at first: she scans, then closes in on it
# with progressively more accurate saccades (seed 4.2.4), then walks to it. A
# cyclist passing in the periphery competes for her attention.
ava: 1
settings:
  frame_rate: 30
  duration: 15
  seed: 5
world:
  bounds: [[-30, -30], [30, 30]]
  figures:
    - name: street
      shape: plane
      size: [60, 60]
      position: [0, 0, 0]
      color: [0.55, 0.55, 0.55]
    - name: ice_cream_truck
      shape: box
      size: [2.2, 5.0, 2.8]
      position: [-9, -6, 0]
      yaw: 30
      color: [0.98, 0.80, 0.85]
      sites:
        window: [1.12, 0, 1.6]
    - name: van
      shape: box
      size: [2.0, 4.8, 2.2]
      position: [8, 5, 0]
      color: [0.90, 0.90, 0.92]
      obstacle: true
    - name: parked_car
      shape: box
      size: [1.8, 4.2, 1.4]
      position: [-6, 7, 0]
      color: [0.10, 0.20, 0.55]
      obstacle: true
    - name: kiosk
      shape: box
      size: [2, 2, 2.5]
      position: [3, 10, 0]
      color: [0.20, 0.55, 0.25]
      obstacle: true
    - name: cyclist
      shape: box
      size: [0.6, 1.7, 1.7]
      color: [0.95, 0.45, 0.05]
      motion:
        path: [[12, -2, 0], [12, 25, 0]]
        speed: 5
        start: 1.0
agents:
  - name: monica
    position: [0, 0]
    heading: 0
    eye_height: 1.55
    walk_speed: 1.2
    distractibility: 0.3
    seed: 21
requests:
  - agent: monica
    action: search
    object: ice_cream_truck
  - agent: monica
    action: walk
    goal: ice_cream_truck
