# A seated operator monitors four instruments on a panel (issue 10). Each signal
# has a bandwidth: 0.05, 0.1, 0.2 and 0.4 Hz, all of equal value. Senders 1964
# found that an instrument's sampling rate rises linearly with its bandwidth.
# Here each instrument falls due 1 / (2 x bandwidth x value) after its last
# sample. When more than one is due, the one with the best SEEV score wins
# (value x overdue - effort, Wickens et al. 2003). See scenarios/README.md,
# "Monitoring from the signal".
ava: 1
settings:
  frame_rate: 30
  duration: 120
  seed: 1
world:
  figures:
    - name: floor
      shape: plane
      size: [8, 8]
      position: [0, 0, 0]
      color: [0.55, 0.55, 0.52]
    - name: desk
      shape: box
      size: [1.6, 0.7, 0.72]
      position: [0, 0.75, 0]
      color: [0.45, 0.32, 0.20]
      obstacle: true
    - name: panel
      shape: box
      size: [1.8, 0.05, 0.9]
      position: [0, 1.15, 0.72]
      color: [0.22, 0.24, 0.26]
      obstacle: true
    - name: dial_a
      shape: cylinder
      radius: 0.08
      height: 0.02
      position: [-0.6, 1.12, 1.15]
      color: [0.95, 0.95, 0.90]
    - name: dial_b
      shape: cylinder
      radius: 0.08
      height: 0.02
      position: [-0.2, 1.12, 1.15]
      color: [0.95, 0.95, 0.90]
    - name: dial_c
      shape: cylinder
      radius: 0.08
      height: 0.02
      position: [0.2, 1.12, 1.15]
      color: [0.95, 0.95, 0.90]
    - name: dial_d
      shape: cylinder
      radius: 0.08
      height: 0.02
      position: [0.6, 1.12, 1.15]
      color: [0.95, 0.95, 0.90]
    - name: back_wall
      shape: box
      size: [8, 0.2, 3]
      position: [0, 3.0, 0]
      color: [0.80, 0.80, 0.76]
    - name: window
      shape: box
      size: [1.4, 0.02, 1.0]
      position: [-2.2, 2.88, 1.3]
      color: [0.60, 0.75, 0.95]
    - name: clock
      shape: cylinder
      radius: 0.15
      height: 0.02
      position: [1.8, 2.88, 2.0]
      color: [0.95, 0.90, 0.30]
agents:
  - name: operator
    position: [0, 0]
    heading: 0
    eye_height: 1.2
    distractibility: 0.1
    seed: 5
requests:
  - agent: operator
    action: monitor
    object: dial_a
    bandwidth: 0.05
  - agent: operator
    action: monitor
    object: dial_b
    bandwidth: 0.1
    mode: parallel
  - agent: operator
    action: monitor
    object: dial_c
    bandwidth: 0.2
    mode: parallel
  - agent: operator
    action: monitor
    object: dial_d
    bandwidth: 0.4
    mode: parallel
