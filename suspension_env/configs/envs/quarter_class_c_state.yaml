# The default benchmark scenario (quarter_class_c: the sedan quarter car on ISO 8608 class C roads at
# 72 km/h, active actuator of +-2.5 kN) with the state observation: the car state, the road height under
# the wheel and the ISO 2631 filter states, which is what the LQR reads (no road preview), so that a
# policy and the LQR decide on the same information.
vehicle: sedan_quarter
road: {kind: iso8608, classes: [C], speed_range: [20.0, 20.0]}   # speed in m/s (72 km/h)
actuator: {mode: active, max_force: 2500.0}   # N
observation: {mode: state}
