# Regression expectations for ice_cream_search.yaml at its default seed (OSMesa
# field of view). Measured at writing: the truck 3 glances, first at 2.2 s; the
# cyclist 1; SearchNet 29 % of the time; demanded rate 0.233 Hz.
ava_expectations: 1
scenario: ice_cream_search.yaml
expect:
  aoi.monica.ice_cream_truck.number_of_glances: {min: 1}
  aoi.monica.ice_cream_truck.time_to_first_glance_ms: [500, 6000]
  aoi.monica.cyclist.number_of_glances: {min: 1}
  shares.monica.source.SearchNet: [0.15, 0.45]
  shares.monica.source.MotionSensor: [0.05, 0.35]
  load.monica.mean_demanded_rate_hz: [0.186, 0.280]     # 0.233 +- 20 %
  load.monica.peak_lists: {max: 5}
  critical_events.unattended: 0
  collisions.total: 0
