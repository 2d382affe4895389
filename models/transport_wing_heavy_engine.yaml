# The transport wing of transport_wing.yaml with one change: the engine's pitch inertia Im is
# 12 times larger (102200 -> 1226400 lb s^2 in), as for a heavy engine hung far forward on a
# long pylon. The engine-pitch (torsion) mode then falls below the first bending mode, so the
# modes change order: the case for mode tracking (`wingmodes compare transport_wing.yaml
# transport_wing_heavy_engine.yaml`). Everything else is as in transport_wing.yaml:
#
# A realistic non-uniform wing: a generic swept, tapered transport in the class of a 70 t
# twin-jet (737/A320 size), inch-pound-second units. The numbers are not any manufacturer's
# data: they were built from textbook scalings for such wings (see e.g. Bisplinghoff, Ashley
# and Halfman, "Aeroelasticity", ch. 3, and Niu, "Airframe Structural Design", ch. 8):
#   chord c(x)/c_root = 1 - 0.72 x (taper ratio 0.28);
#   m  = 0.060 c^1.3 lb s^2/in^2 (structure plus fuel, about 3.7 t per side);
#   mass centre aft of the elastic axis by 8 + 10 c in (me < 0: aft);
#   Im = m (k^2 + e^2) with k = 20 + 40 c in (inertia about the mass centre plus the offset);
#   EI = 6.0e10 c^3.6 lb in^2, GJ = 4.0e10 c^3.4 lb in^2 (wing box depth ~ c, skin ~ c^1.6).
# The engine (about 2.45 t with pylon) hangs 80 in ahead of the elastic axis at 34 % span; the
# half fuselage carries 15 t with its mass centre 50 in aft of the root point.
name: generic transport wing with a heavy-inertia engine
units: in-lb-s
semispan: 600.0
sweep_deg: 25.0
stations:
  - { x: 0, m: 0.06, me: -1.08, Im: 235.4, EI: 6e10, GJ: 4e10 }
  - { x: 0.1, m: 0.05445, me: -0.9408, Im: 193.9, EI: 4.585e10, GJ: 3.103e10 }
  - { x: 0.2, m: 0.04902, me: -0.8118, Im: 157.7, EI: 3.428e10, GJ: 2.358e10 }
  - { x: 0.3, m: 0.04373, me: -0.6927, Im: 126.3, EI: 2.499e10, GJ: 1.749e10 }
  - { x: 0.4, m: 0.03858, me: -0.5833, Im: 99.5, EI: 1.766e10, GJ: 1.26e10 }
  - { x: 0.5, m: 0.03359, me: -0.4837, Im: 76.81, EI: 1.203e10, GJ: 8.771e9 }
  - { x: 0.6, m: 0.02876, me: -0.3935, Im: 57.87, EI: 7.831e9, GJ: 5.846e9 }
  - { x: 0.7, m: 0.02411, me: -0.3125, Im: 42.33, EI: 4.807e9, GJ: 3.687e9 }
  - { x: 0.8, m: 0.01967, me: -0.2407, Im: 29.81, EI: 2.733e9, GJ: 2.163e9 }
  - { x: 0.9, m: 0.01544, me: -0.1779, Im: 19.98, EI: 1.399e9, GJ: 1.149e9 }
  - { x: 1, m: 0.01147, me: -0.1238, Im: 12.5, EI: 6.136e8, GJ: 5.277e8 }
fuselage:
  mass: 86.0               # half of 30 t, lb s^2/in
  e: -50.0
  pitch_inertia: 1.4e7     # about the root point, contains mass*e^2 = 2.15e5
  roll_inertia: 4.2e5
point_masses:
  # Im = 12 x the transport wing's 102200: the one change
  - { name: engine, x: 0.34, mass: 14.0, me: 1120.0, Im: 1226400.0 }
analysis:
  case: symmetric
  coupling: coupled
  bending_modes: 10
  torsion_modes: 8
