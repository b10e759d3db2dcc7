# Expectations for load variant 3 at its default seed (the rendered field of view).
# One run: the car's one close pass; its verdict at this seed. The probability
# over seeds is checked by tests/reports/test_load_trend.cpp and, for ava check,
# with --runs (scenarios/README.md).
ava_expectations: 1
scenario: road_crossing_load3.yaml
expect:
  critical_events.total: 1
  critical_events.car_close.unattended: 1
  collisions.total: 0
  aoi.stanley.car.number_of_glances: {min: 1}
  aoi.stanley.traffic_light.yellow.number_of_glances: {min: 1}
  aoi.stanley.phone.number_of_glances: {min: 2}
  aoi.stanley.shop.window.number_of_glances: {min: 1}

