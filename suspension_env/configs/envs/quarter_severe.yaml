# Where the linear theory stops: the sedan with bump stops (+-60 mm), one-sided tire contact and a
# saturating +-2.5 kN actuator on ISO 8608 class D or E roads at 30 m/s (108 km/h).
vehicle: sedan_quarter
vehicle_overrides:
  bump_stops: {compression: 0.06, extension: 0.06, stiffness: 200000.0}
road: {kind: iso8608, classes: [D, E], speed_range: [30.0, 30.0]}
contact: one_sided
# The model state is observed (what the LQR and the MPC read; no road preview), so that the trained
# policy and the classical references decide on the same information.
observation: {mode: state}
