# Regression expectations for road_crossing.yaml at its default seed, with the
# rendered (OSMesa) field of view: `ava check scenarios/road_crossing.yaml
# --expect scenarios/road_crossing.expect.yaml`. Measured at writing (issue 9): yellow
# lamp 1 glance, car 2, demanded rate 0.634 Hz, peak lists 4.
ava_expectations: 1
scenario: road_crossing.yaml
expect:
  # Seed 1 pursues the car (distracted, D = 0.4) through the second monitoring round, which
  # ends when he leaves the road: one glance since the logs follow the line of sight and a
  # labile saccade is cancelled when its request ends (issue 9). Over seeds 1-40 the light
  # is glanced at again in most runs (tests/sim/test_road_crossing.cpp).
  aoi.stanley.traffic_light.yellow.number_of_glances: {min: 1}
  aoi.stanley.traffic_light.yellow.time_to_first_glance_ms: {max: 1000}
  aoi.stanley.car.number_of_glances: {min: 1}
  aoi.stanley.road.right.number_of_glances: {min: 1}
  aoi.stanley.table.number_of_glances: {min: 1}
  critical_events.total: 1
  critical_events.unattended: 0
  # Fixation timing is a distribution now (issue 10): at seed 1 the car is first fixated
  # 666 ms after its onset, within the 1 s deadline.
  critical_events.car_close.latency_ms: [0, 1000]
  collisions.total: 0
  load.stanley.mean_demanded_rate_hz: [0.507, 0.760]    # 0.634 +- 20 %
  load.stanley.peak_lists: {max: 6}
  # Sample to sample (issue 10): 4.76 s at seed 1, the threshold 3 s plus the walk's glances.
  monitor.stanley.traffic_light.yellow.max_interval_s: {max: 5.5}
  shares.stanley.level.spontaneous: [0.25, 0.6]
