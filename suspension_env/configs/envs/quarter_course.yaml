# The bump-and-pothole course: the sedan with bump stops (+-60 mm), one-sided tire contact and a
# saturating +-2.5 kN actuator drives a course of bumps, potholes and steps up and down on top of an
# ISO 8608 class B road, at a speed drawn from 36 .. 90 km/h per episode. Observation: the model state
# (what the LQR and the MPC read), no preview: the events arrive unannounced.
#
# The course is drawn per episode from the episode's seed (road.events.random, suspension_env.roads.layouts):
# one seed gives one layout, and held-out seeds give layouts never seen in training. From the episode's
# generator, after its speed and its road's phases, in this order:
#   - the number of events, uniform on 5 .. 9;
#   - for each event, in road order: its type, with probabilities 2 : 1 : 2 : 2 (half-sine bump, cosine
#     bump, pothole, step); its sizes, each uniform on its range below (a pothole's shape cosine or
#     rectangular with probability 1/2 each); a step goes up or down with probability 1/2 when the road is
#     at its base level, and the next step comes back down (or up) by the same height;
#   - its position: the course from 5 m ahead of the wheel at the start of the episode to 5 m before its last
#     position (speed x 10 s: 100 .. 250 m) is cut into as many equal slots as there are events; each event
#     lies uniformly in its own slot with 2 m of plain road after it, so events never overlap.
#   half-sine bump: height 4 .. 12 cm, length 0.4 .. 1.0 m
#   cosine bump:    height 4 .. 12 cm, length 1.0 .. 2.0 m
#   pothole:        depth  4 .. 8 cm,  length 0.3 .. 0.8 m, cosine or rectangular
#   step:           height 4 .. 6 cm (up or down), ramp 0.05 .. 0.2 m
# The events of an episode are in the reset info["road_events"] (positions from the wheel at the episode's start).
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
    random:
      count: [5, 9]
      first: 5.0       # m, no event starts nearer to the wheel at the start of the episode
      clearance: 5.0   # m, no event ends within this of the wheel's last position
      gap: 2.0         # m of plain road after every event
      types:
        half_sine_bump: {weight: 2, height: [0.04, 0.12], length: [0.4, 1.0]}
        cosine_bump: {weight: 1, height: [0.04, 0.12], length: [1.0, 2.0]}
        pothole: {weight: 2, depth: [0.04, 0.08], length: [0.3, 0.8], shape: [cosine, rectangular]}
        step: {weight: 2, height: [0.04, 0.06], ramp_length: [0.05, 0.2]}
