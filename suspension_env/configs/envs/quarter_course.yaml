# The bump-and-pothole course: the sedan with bump stops (+-60 mm), one-sided tire contact and a
# saturating +-2.5 kN actuator drives a fixed course of bumps, potholes and a step up and down
# (4 to 12 cm) on top of an ISO 8608 class B road, at a speed drawn from 36 .. 90 km/h per episode.
# The course is deterministic (positions from the wheel at the start of the episode); the road under
# it and the speed are drawn per episode. Observation: the model state (what the LQR and the MPC
# read), no preview: the events arrive unannounced.
vehicle: sedan_quarter
vehicle_overrides:
  bump_stops: {compression: 0.06, extension: 0.06, stiffness: 200000.0}
contact: one_sided
observation: {mode: state}
road:
  kind: iso8608
  classes: [B]
  speed_range: [10.0, 25.0]   # m/s (36 .. 90 km/h)
  events:
    - {type: half_sine_bump, height: 0.06, length: 0.5, start: 8.0}
    - {type: pothole, depth: 0.05, length: 0.6, start: 22.0}
    - {type: cosine_bump, height: 0.10, length: 1.5, start: 36.0}
    - {type: step, height: 0.04, start: 50.0, ramp_length: 0.1}
    - {type: step, height: -0.04, start: 62.0, ramp_length: 0.1}
    - {type: half_sine_bump, height: 0.12, length: 0.8, start: 76.0}
    - {type: pothole, depth: 0.08, length: 0.4, start: 90.0, shape: rectangular}
