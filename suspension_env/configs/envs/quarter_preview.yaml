# The default quarter-car task (sedan, class C at 72 km/h, +-2.5 kN) observing, besides the sensors,
# the road height 0.2 .. 2.0 m ahead of the wheel (10 points).
vehicle: sedan_quarter
road: {kind: iso8608, classes: [C], speed_range: [20.0, 20.0]}
observation: {mode: sensors, preview: [0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0]}
