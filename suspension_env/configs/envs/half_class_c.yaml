# The report's half car (CG assumed mid-wheelbase) with active actuators at both axles on ISO 8608
# class C roads at 72 km/h; comfort at the CG; the half car's own default reward weights.
vehicle: service_vehicle_half
road: {kind: iso8608, classes: [C], speed_range: [20.0, 20.0]}
