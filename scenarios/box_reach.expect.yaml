# Regression expectations for box_reach.yaml at its default seed (OSMesa field
# of view). Measured at writing: lamp 4 glances, each handle 2, demanded rate
# 0.640 Hz, ReachNet 24 % of the time.
ava_expectations: 1
scenario: box_reach.yaml
expect:
  aoi.bill.box1.left_handle.number_of_glances: {min: 1}
  aoi.bill.box1.right_handle.number_of_glances: {min: 1}
  aoi.bill.table.center.number_of_glances: {min: 1}
  aoi.bill.machine.lamp.number_of_glances: {min: 3}
  monitor.bill.machine.lamp.max_interval_s: {max: 6}
  shares.bill.source.ReachNet: [0.1, 0.4]
  shares.bill.level.exogenous: {max: 0.1}
  load.bill.mean_demanded_rate_hz: [0.512, 0.767]       # 0.640 +- 20 %
  load.bill.peak_lists: {max: 4}
  critical_events.unattended: 0
  collisions.total: 0
