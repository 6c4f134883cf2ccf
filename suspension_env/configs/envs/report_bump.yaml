# The student report's scenario (shared/seeds/001_*): the service-vehicle half car at 20 km/h,
# a half-sine bump 15 cm high and 1.2 m long whose leading edge is 10 m ahead of the front tire at
# t = 0; the car starts at rest (no warm-up). With zero action the episode metrics equal those of
# suspension_env.analysis.simulate for the passive half car.
vehicle: service_vehicle_half
road:
  kind: events
  speed_range: [5.555555555555555, 5.555555555555555]   # m/s (20 km/h)
  events:
    - {type: half_sine_bump, height: 0.15, length: 1.2, start: 10.0}
warmup: 0.0
episode_duration: 4.0
