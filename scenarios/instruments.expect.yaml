# Regression expectations for instruments.yaml at its default seed (OSMesa field of
# view). Measured at writing: glances at dial_a..dial_d 40, 45, 46, 80; demanded
# 1.5 Hz (2 x bandwidth summed: 0.1 + 0.2 + 0.4 + 0.8), monitoring glances 1.22 per
# second; dial_a never went unsampled past its 10 s (longest 5.1 s). Over seeds
# 1-40 the sampling rates rise linearly with bandwidth (Senders 1964):
# tests/reports/test_fidelity_timing.cpp.
ava_expectations: 1
scenario: instruments.yaml
expect:
  aoi.operator.dial_a.number_of_glances: [20, 60]
  aoi.operator.dial_d.number_of_glances: {min: 60}
  monitor.operator.dial_a.max_interval_s: {max: 10}
  monitor.operator.dial_a.share_over_threshold: 0
  load.operator.mean_demanded_rate_hz: [1.49, 1.51]
  load.operator.mean_achieved_rate_hz: [1.0, 1.6]
  shares.operator.level.intentional: [0.5, 0.8]
  shares.operator.level.exogenous: 0
  collisions.total: 0
