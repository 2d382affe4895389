# A lumped stick model, as finite-element users build one for a dynamic analysis: the wing is a
# massless beam along the elastic axis whose inertia sits in five lumps at its nodes, each with
# its mass, its static moment about the elastic axis (me > 0: mass centre forward) and its
# polar inertia about the axis (Im, which contains mass*e^2). Between nodes the beam has
# constant EI and GJ, so both step at every node (two stations at one x). The numbers are
# those of a generic swept wing of about 5 t per side in inch-pound-second units, not any
# manufacturer's data: node 2 carries an engine hung ahead of the axis, node 5 a tip tank.
# Because all the mass is in the lumps, the exact modes lie in the span of the enriched
# basis (the static responses at the nodes, docs/method.md "Enrichment for concentrated
# masses and steps"): the Ritz frequencies equal the beam's to rounding. With the cantilever
# basis (--basis cantilever) they converge only like 1/M.
name: lumped stick model
units: in-lb-s
semispan: 500.0
sweep_deg: 30.0
stations:
  # root bay, x = 0 to 0.2
  - { x: 0.0, m: 0, me: 0, Im: 0, EI: 4.0e10, GJ: 2.8e10 }
  - { x: 0.2, m: 0, me: 0, Im: 0, EI: 4.0e10, GJ: 2.8e10 }
  # inner bay
  - { x: 0.2, m: 0, me: 0, Im: 0, EI: 2.2e10, GJ: 1.6e10 }
  - { x: 0.4, m: 0, me: 0, Im: 0, EI: 2.2e10, GJ: 1.6e10 }
  # mid bay
  - { x: 0.4, m: 0, me: 0, Im: 0, EI: 1.1e10, GJ: 8.0e9 }
  - { x: 0.6, m: 0, me: 0, Im: 0, EI: 1.1e10, GJ: 8.0e9 }
  # outer bay
  - { x: 0.6, m: 0, me: 0, Im: 0, EI: 4.5e9, GJ: 3.5e9 }
  - { x: 0.8, m: 0, me: 0, Im: 0, EI: 4.5e9, GJ: 3.5e9 }
  # tip bay
  - { x: 0.8, m: 0, me: 0, Im: 0, EI: 1.4e9, GJ: 1.1e9 }
  - { x: 1.0, m: 0, me: 0, Im: 0, EI: 1.4e9, GJ: 1.1e9 }
fuselage:
  mass: 60.0               # half of about 23 t, lb s^2/in
  e: -40.0
  pitch_inertia: 9.0e6     # about the root point, contains mass*e^2 = 9.6e4
  roll_inertia: 3.0e5
point_masses:
  - { name: node 1, x: 0.2, mass: 4.0, me: -30.0, Im: 1.6e4 }
  - { name: node 2 (engine), x: 0.4, mass: 9.0, me: 540.0, Im: 5.2e4 }
  - { name: node 3, x: 0.6, mass: 2.6, me: -18.0, Im: 6.0e3 }
  - { name: node 4, x: 0.8, mass: 1.6, me: -10.0, Im: 2.5e3 }
  - { name: node 5 (tip tank), x: 1.0, mass: 1.2, me: 6.0, Im: 1.5e3 }
analysis:
  case: symmetric
  coupling: coupled
  bending_modes: 8
  torsion_modes: 8
