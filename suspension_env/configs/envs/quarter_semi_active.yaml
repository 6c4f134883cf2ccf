# The default quarter-car task with a semi-active damper of 300 .. 5000 N*s/m in place of the passive one.
vehicle: sedan_quarter
road: {kind: iso8608, classes: [C], speed_range: [20.0, 20.0]}
actuator: {mode: semi_active, c_min: 300.0, c_max: 5000.0}
# The model state is observed (what the LQR and the MPC read; no road preview), so that the trained
# policy and the classical references decide on the same information.
observation: {mode: state}
