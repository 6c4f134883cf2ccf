# The sedan full car (configs/vehicles/sedan_full.yaml) with an active actuator of +-2.5 kN at each
# corner on ISO 8608 class C roads at 72 km/h: left and right tracks with the isotropic-surface
# coherence at the car's track width; comfort at the seat over the CG plus We pitch and roll; sensors
# observation; the full car's own default reward weights (FULL_CAR_DEFAULTS).
vehicle: sedan_full
road: {kind: iso8608, classes: [C], speed_range: [20.0, 20.0], tracks: isotropic}
actuator: {mode: active, max_force: 2500.0}
