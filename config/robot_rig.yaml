# pneumarm rig profile: config/robot.yaml (the paper's design model) with 2 physical
# unknowns fitted to the two 134 kg rows of the paper's Table 3 ONLY (PPVA and SPVA), 3 held at stated values; the
# other six rows are checked (their tracking columns follow from eq. 5's mass scaling).
# Written by:
#   pneumarm calibrate --max-evaluations 150 --seeds 3 --algorithm crs2 --out config/robot_rig.yaml
# Objective: the mean over 3 noise seed(s) (run seeds 1..3) of the sum over the two runs and
# the four Table 3 columns (steady-state max and mean, tracking max and mean) of
# ln(ours / paper)^2. NLopt GN_CRS2_LM over the unknowns scaled to [0, 1];
# 155 evaluations (evaluation budget used), best objective 0.7438594636393797.
# Fitted (bounds; why):
#   flow_gain_scale = 0.3459208136011595 -  [0.2, 1]; start 0.45; Table 1 gives k_q in kg/s: read as kg/(s V) (the design model) the scale is 1; read as the flow at full opening (per unit of normalised command) it is 1/5; the rig lies between
#   dead_zone_fraction = 0.0519189058689776 -  [0.03, 0.07]; start 0.05; the valve's true overlap: the paper's 'about 5 %' +-40 %; the driver's dead-zone inverse keeps its 0.25 V (5 %) estimate, so this is the mismatch
# Held at stated values (Table 3 does not pin them; the profile below):
#   coulomb_n = 25; config/robot.yaml's F_c (an assumption there: about 5 % of A * p_supply for a lubricated 32 mm seal); Table 3 does not pin it (calibrate's identifiability)
#   static_to_coulomb_ratio = 1.6; config/robot.yaml's F_s / F_c = 40 / 25 (an assumption there); Table 3 does not pin it
#   loop_delay_s = 0.0018; one control period of the paper's 1.8 ms dSPACE cycle (the command computed from a sample goes out at the next tick): an assumption, as no log of the paper's rig exists to identify it from; 0 to 15 ms move the 134 kg rows within the roughness
# Identifiability: each unknown sliced over its bounds (evenly, and 1 % and 3 % of the box either side), the others held at the fit; the objective's roughness: sd 0.0272 over 10 seeds, so the tolerance on a mean over 3 seed(s) is 2 sd / sqrt(3) = 0.0315 (objective at the point 0.7439)
#   unknown                          value          within tolerance               verdict            profile min..max
#   flow_gain_scale          fitted  0.345921 -     [0.3379, 0.3459] of [0.2, 1]   pinned             0.727..3.449
#   coulomb_n                fixed   25 N           [22.9, 25] of [10, 80]         pinned             0.731..5.879
#   static_to_coulomb_ratio  fixed   1.6 -          [1.375, 1.615] of [1, 2.5]     pinned             0.741..1.390
#   loop_delay_s             fixed   0.0018 s       [0.0018, 0.001875] of [0, 0.015] pinned             0.744..1.053
#   dead_zone_fraction       fitted  0.0519189 -    [0.05192, 0.05192] of [0.03, 0.07] pinned             0.744..44.026
# Over the report's seeds, 134 kg [mm] (mean +- sd):
#   134 ppva: steady_state_max_mm 0.440 +- 0.013 steady_state_avg_mm 0.383 +- 0.006 tracking_max_mm 6.358 +- 0.004 tracking_avg_mm 3.861 +- 0.005
#   134 spva: steady_state_max_mm 0.436 +- 0.016 steady_state_avg_mm 0.382 +- 0.008 tracking_max_mm 6.357 +- 0.004 tracking_avg_mm 3.862 +- 0.007
# The best evaluation's figures at run seed 1 [mm] (the paper's are in
# config/reference/paper_table3.csv; reproduce --robot gives these exactly):
#   134 ppva: steady-state max 0.45500000000001095, mean 0.39732327780279464, tracking max 6.35738703610339, mean 3.860156078401052
#   134 spva: steady-state max 0.4649999999999932, mean 0.3963777577667699, tracking max 6.360431649464426, mean 3.855135803570166
# Its objective per seed: 0.7490657756208343 0.724225083435201 0.7582875318621037
# flow_gain_scale multiplies every valve conductance (metering edges and leaks) and the
# linear-model gain; coulomb_n and static_n are F_c and the ratio times F_c.

pneumatics:  # the pneumatic actuator of joint 1
  substeps: 4  # sub-steps of the stiff pneumatic states per physics step (docs/pneumatics.md, "Choosing the timestep") (setting)
  cylinder:  # rodless double-acting cylinder of joint 1
    area_m2: 0.000804  # [m^2] piston cross-section (Table 1, 32 mm bore) (paper)
    swept_volume_m3: 0.000362  # [m^3] area times stroke (Table 1; stroke = V / A = 0.450 m) (paper)
    dead_volume_a_m3: 1.5e-05  # [m^3] chamber A's volume at y = 0 with port and hose (end cap plus ~0.2 m of 8 mm hose, 4 % of V) (assumption)
    dead_volume_b_m3: 1.5e-05  # [m^3] chamber B's volume at y = stroke (as chamber A) (assumption)
  valve:  # 5/3 proportional valve
    flow_model: iso6358  # iso6358 (nonlinear orifices) | linear (k_q, as eq. 5) (setting)
    max_command_v: 5  # [V] command for full spool stroke (paper 5.1: -5 to +5 V) (paper)
    dead_zone_fraction: 0.0519189058689776  # [-] overlap toward the P->A edges, fraction of the half stroke (paper 5.3: about 5 %) (fitted by pneumarm calibrate; nominal 0.05)
    # dead_zone_negative_fraction (the P->B edges): absent, as dead_zone_fraction: the fit's one
    # symmetric dead zone (calibrate wrote it as 0.0519189058689776, the same value), left out so
    # that a sweep or --set of dead_zone_fraction reaches both sides, as on config/robot.yaml
    null_offset_v: 0  # [V] the command at which the spool sits centred (0: an ideal valve) (assumption)
    spool_max_rate_per_s: 0  # [1/s] spool slew-rate limit in half strokes per second (0: none) (assumption)
    hysteresis_fraction: 0  # [-] full width of the play between command and spool, fraction of the half stroke (0: none) (assumption)
    spool_order: 1  # order of the spool dynamics (1st order is enough below 100 Hz) (assumption)
    spool_bandwidth_hz: 100  # [Hz] spool -3 dB bandwidth (Festo MPYE class: 65-125 Hz by size) (assumption)
    spool_damping_ratio: 0.7  # [-] damping ratio of the 2nd-order spool (assumption)
    sonic_conductance_m3_per_s_pa: 2.0447379291964537e-08  # [m^3/(s Pa)] one fully open metering edge (5.9 l/(s bar): Table 1's k_q just outside the dead zone at P0) (fitted by pneumarm calibrate; nominal 5.911e-08)
    critical_pressure_ratio: 0.3  # [-] ISO 6358 critical pressure ratio b (typical of spool valves) (assumption)
    laminar_pressure_ratio: 0.995  # [-] ISO 6358 pressure ratio where the flow turns laminar (assumption)
    leak_conductance_supply_m3_per_s_pa: 1.0377624408034785e-10  # [m^3/(s Pa)] leak of each closed supply edge (0.5 % of full opening) (fitted by pneumarm calibrate; nominal 3e-10)
    leak_conductance_exhaust_m3_per_s_pa: 1.4115644719808913e-10  # [m^3/(s Pa)] leak of each exhaust edge (1.36 x the supply leak centres the equilibrium at P0) (fitted by pneumarm calibrate; nominal 4.0806e-10)
    flow_gain_kg_per_s_v: 0.002317669451127769  # [kg/(s V)] linear flow law's gain (Table 1 k_q) (fitted by pneumarm calibrate; nominal 0.0067)
    linear_limit_band_fraction: 0.02  # [-] linear flow law: the flow fades over this fraction of (supply - exhaust) next to either limit (assumption)
    supply_pressure_pa: 6e+05  # [Pa] supply pressure, absolute (6 bar shop air) (assumption)
    exhaust_pressure_pa: 101325  # [Pa] exhaust pressure, absolute (the standard atmosphere) (assumption)
  thermodynamics:  # the chambers' gas
    model: polytropic  # polytropic (the paper's, T fixed) | energy (temperature states, wall heat transfer) (setting)
    gas_constant_j_per_kg_k: 286.9  # [J/(kg K)] specific gas constant (Table 1) (paper)
    heat_capacity_ratio: 1.4  # [-] ratio of specific heats r (Table 1; energy model) (paper)
    polytropic_exponent: 1.4  # [-] polytropic exponent (Table 1 r: adiabatic) (paper)
    supply_temperature_k: 293.15  # [K] supply air temperature (Table 1 T) (paper)
    wall_temperature_k: 293.15  # [K] cylinder wall temperature (ambient) (assumption)
    wall_heat_transfer_w_per_m2_k: 30  # [W/(m^2 K)] wall heat transfer coefficient (energy model; 10-50 in the literature) (assumption)
    initial_pressure_pa: 385000  # [Pa] both chambers' pressure at the start (Table 1 P0) (paper)
  friction:  # the piston's seals
    model: lugre  # viscous | lugre | stribeck (setting)
    viscous_n_s_per_m: 266.55  # [N s/m] viscous friction C_f (Table 1) (paper)
    coulomb_n: 25  # [N] Coulomb friction F_c (32 mm rodless cylinder: ~3 % of A x 1 bar) (assumption)
    static_n: 40  # [N] static (breakaway) friction F_s, at least F_c (1.6 x Coulomb) (assumption)
    stribeck_velocity_m_per_s: 0.02  # [m/s] Stribeck velocity (assumption)
    bristle_stiffness_n_per_m: 1e+06  # [N/m] LuGre bristle stiffness sigma0 (40 um presliding at F_s) (assumption)
    bristle_damping_n_s_per_m: 3000  # [N s/m] LuGre bristle damping sigma1 (the stuck piston at zeta ~ 0.15) (assumption)
    smoothing_velocity_m_per_s: 0.001  # [m/s] tanh width of the Stribeck map (assumption)
    pressure_coefficient_n_per_pa: 0  # [N/Pa] rise of F_c and F_s per Pa of summed chamber gauge pressure (0: none; Belforte et al. 2003: about linear) (assumption)
  supply:  # what feeds the valve's P port
    model: ideal  # ideal (constant supply pressure) | line (a volume behind a regulator) (setting)
    volume_m3: 5e-04  # [m^3] line: hose and base profiles (~3 m of 8 mm hose) (assumption)
    regulator_conductance_m3_per_s_pa: 2e-08  # [m^3/(s Pa)] line: the regulator's sonic conductance (1/8" regulator, ~1000 Nl/min) (assumption)
  loop_delay:  # the rig's loop delay
    valve_command_s: 0.0018  # [s] transport delay of the valve command: A/D, computation, D/A and the sensor's latency (0: the design model) (held at a stated value by pneumarm calibrate; nominal 0)
belt:  # the timing belt from the cylinder's clamp to joint 1's pulley
  model: rigid  # rigid (the design model) | flexible (a spring-damper mode, sim/belt.hpp) (setting)
  stiffness_n_per_m: 2300000  # [N/m] flexible: the two branches' stiffness at the piston (HTD 5M, 2 c_spec / 0.55 m) (assumption)
  damping_n_s_per_m: 235  # [N s/m] flexible: the belt's damping at the piston (damping ratio ~0.05 at 134 kg) (assumption)
sensors:  # the piston position and chamber pressure sensors
  position_resolution_m: 5e-06  # [m] position quantisation step (magnetostrictive sensor on RS-485, 5 um; 0: none) (assumption)
  position_noise_std_m: 2e-06  # [m] position noise standard deviation (assumption)
  pressure_resolution_pa: 250  # [Pa] pressure quantisation step (12-bit A/D over 0-10 bar; 0: none) (assumption)
  pressure_noise_std_pa: 500  # [Pa] pressure noise standard deviation (0.05 % of 10 bar) (assumption)
  seed: 1  # noise stream, combined with each run's seed (setting)
