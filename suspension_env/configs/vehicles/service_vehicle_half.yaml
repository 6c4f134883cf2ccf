# The 4-DOF half car of the student report (shared/seeds/001_*): a service vehicle on soft tires.
# ASSUMPTION: the report gives the wheelbase (2.5 m) but not the centre-of-gravity position;
# lf = lr = 1.25 m (CG at mid-wheelbase) is assumed here. The pitch inertia comes from the stated
# radius of gyration, iy = ms * R^2 with R = 1.55 m (1238.4 kg*m^2).
type: half_car
ms: 515.45               # kg
radius_of_gyration: 1.55 # m, sets iy = ms * R^2
muf: 23.61               # kg
mur: 28.0                # kg
kf: 12394.0              # N/m
kr: 14662.0              # N/m
cf: 692.7                # N*s/m
cr: 817.6                # N*s/m
ktf: 181818.8            # N/m
ktr: 181818.8            # N/m
ctf: 138.0               # N*s/m
ctr: 138.0               # N*s/m
lf: 1.25                 # m (assumed, see above)
lr: 1.25                 # m (assumed, see above)
