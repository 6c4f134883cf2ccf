# The quarter car of MATLAB's "Robust Control of an Active Suspension" example.
type: quarter_car
ms: 300.0     # kg
mu: 60.0      # kg
ks: 16000.0   # N/m
kt: 190000.0  # N/m
cs: 1000.0    # N*s/m
ct: 0.0       # N*s/m
