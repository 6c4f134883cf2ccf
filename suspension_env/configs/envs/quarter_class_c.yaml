# The default benchmark scenario: the sedan quarter car on ISO 8608 class C roads at 72 km/h,
# active actuator of +-2.5 kN, sensors observation.
vehicle: sedan_quarter
road:
  kind: iso8608
  classes: [C]
  speed_range: [20.0, 20.0]   # m/s (72 km/h)
actuator:
  mode: active
  max_force: 2500.0   # N
