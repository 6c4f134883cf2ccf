# A mid-size sedan as a 7-DOF full car (heave, pitch, roll, four wheel hops). SI units throughout.
# Per corner it stays close to the sedan_quarter preset (350 kg sprung, 50 kg unsprung, 20 N/mm spring,
# 180 N/mm tire, 1852 N*s/m damper): 1400 kg body = 4 x 350 kg, split 53.7 % front by the CG position.
# Sources and assumptions:
# - Mass, wheelbase 2.70 m and tracks 1.55 m: typical of the D segment (e.g. the mid-size sedans of
#   Heydinger et al., "Measured vehicle inertial parameters - NHTSA's data through November 1998",
#   SAE 1999-01-1336: 1300-1600 kg, wheelbase 2.6-2.8 m, track 1.5-1.6 m).
# - Pitch inertia from a dynamic index iy / (ms lf lr) = 1, the usual passenger-car value (Gillespie,
#   Fundamentals of Vehicle Dynamics, 1992, ch. 5): iy = 1400 * 1.25 * 1.45 = 2537.5 kg m^2.
# - Roll inertia 550 kg m^2 (a roll radius of gyration of 0.63 m, within the SAE 1999-01-1336 range
#   for mid-size sedans).
# - Equal spring rates front and rear give the rear a slightly higher ride frequency (1.25 Hz vs
#   1.16 Hz), as Olley's rule asks.
# - Anti-roll bars, wheel rates: front 10 kN/m, rear 4 kN/m (roll stiffness karb*t^2: 24 and
#   9.6 kN m/rad beside the springs' 24 kN m/rad per axle), front-biased as usual for understeer.
type: full_car
ms: 1400.0       # kg, sprung mass
ix: 550.0        # kg*m^2, roll inertia
iy: 2537.5       # kg*m^2, pitch inertia
muf: 50.0        # kg, per front wheel
mur: 50.0        # kg, per rear wheel
kf: 20000.0      # N/m per front corner (20 N/mm)
kr: 20000.0      # N/m per rear corner
cf: 1852.0       # N*s/m per front corner (the sedan_quarter damper)
cr: 1852.0       # N*s/m per rear corner
ktf: 180000.0    # N/m per front tire (180 N/mm)
ktr: 180000.0    # N/m per rear tire
ctf: 0.0         # N*s/m
ctr: 0.0         # N*s/m
lf: 1.25         # m, CG to front axle
lr: 1.45         # m, CG to rear axle
tf: 1.55         # m, front track
tr: 1.55         # m, rear track
karb_f: 10000.0  # N/m, front anti-roll bar (at the wheel)
karb_r: 4000.0   # N/m, rear anti-roll bar
