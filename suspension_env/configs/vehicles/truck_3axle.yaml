# A laden 3-axle (6x4) rigid truck as a body and three axles: heave, pitch and roll of the body, six wheels
# (a steered front axle and a rear tandem). SI units throughout; the wheel values are per wheel station (a
# dual-tyred rear wheel station counts as one wheel with the stiffness of its pair).
# Sources and assumptions (the numbers are representative values inside the published ranges, not one
# measured truck's data):
# - Layout and masses: a 26 t GVW rigid truck; 20 t sprung, front axle 0.7 t and tandem axles 1.1 t each
#   unsprung, wheelbase 4.5 m to the tandem centre with a 1.35 m tandem spread, as in the 3-axle rigid
#   trucks of D. Cebon, "Handbook of Vehicle-Road Interaction", Swets & Zeitlinger 1999, ch. 3-4 (vehicle
#   parameters for road-damage simulation), and B. Li, "3-D dynamic modeling and simulation of a multi-degree
#   of freedom 3-axle rigid truck with trailing arm bogie suspension", M.Eng. thesis, University of
#   Wollongong 2006.
# - CG 3.3 m behind the front axle: about 36 % of the sprung weight on the front axle (lever rule over the
#   tandem centre; the tandem axles share theirs by their springs, solved from the assembled stiffness).
# - Inertias (ASSUMPTION): pitch 1.2e5 kg m^2 (radius of gyration 2.45 m, about half the wheelbase) and roll
#   1.6e4 kg m^2 (0.9 m), the magnitudes of the laden rigid trucks in the sources above.
# - Springs: front leaf 300 kN/m, rear tandem 500 kN/m per wheel; tyres 900 kN/m (single front) and
#   1.6 MN/m (dual rear pair): body ride frequencies near 1.3 Hz front and 1.7 Hz rear, wheel hop near
#   9-10 Hz, the usual heavy-truck values (Cebon 1999, ch. 4; Gillespie, "Fundamentals of Vehicle
#   Dynamics", SAE 1992, ch. 5).
# - Dampers: 10 and 14 kN s/m per wheel (about 0.15-0.2 of critical for the body modes); anti-roll bar on the
#   front axle only (150 kN/m at the wheel), the tandem's roll stiffness from its springs.
type: axles
body:
  mass: 20000.0      # kg, sprung mass
  iy: 120000.0       # kg*m^2, pitch inertia (assumed, see above)
  ix: 16000.0        # kg*m^2, roll inertia (assumed, see above)
  dofs: [heave, pitch, roll]
axles:
  - name: front
    x: 3.3           # m ahead of the CG
    track: 2.05      # m
    mass: 350.0      # kg per wheel
    k: 300000.0      # N/m per wheel (leaf spring)
    c: 10000.0       # N*s/m per wheel
    kt: 900000.0     # N/m per tyre
    karb: 150000.0   # N/m, anti-roll bar at the wheel
  - name: drive_1
    x: -1.2          # m (tandem centre 1.875 m behind the CG, spread 1.35 m)
    track: 1.85      # m between the dual-tyre centres
    mass: 550.0      # kg per wheel station (axle half, hub, dual tyres)
    k: 500000.0      # N/m per wheel station
    c: 14000.0       # N*s/m
    kt: 1600000.0    # N/m, the dual tyre pair
  - name: drive_2
    x: -2.55         # m
    track: 1.85      # m
    mass: 550.0      # kg
    k: 500000.0      # N/m
    c: 14000.0       # N*s/m
    kt: 1600000.0    # N/m
