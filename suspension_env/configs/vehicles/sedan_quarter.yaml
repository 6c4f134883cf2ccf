# The worked example of the quarter-car analysis page (shared/seeds/000_*):
# ms = 350 kg, mu = 50 kg, ks = 20 N/mm, kt = 180 N/mm, damping ratio 0.35 with c = 2*zeta*sqrt(ks*ms)
# (c = 1852 N*s/m). SI units throughout.
type: quarter_car
ms: 350.0            # kg, sprung mass of the corner
mu: 50.0             # kg, unsprung mass
ks: 20000.0          # N/m  (20 N/mm)
kt: 180000.0         # N/m  (180 N/mm)
damping_ratio: 0.35  # -, sets cs = 2*zeta*sqrt(ks*ms)
ct: 0.0              # N*s/m
