"""A reference rig: one pneumatic positioning axis simulated from the physics, written
independently of pneumarm's own models, to judge `pneumarm identify --model piston` on
logs of a plant that is not its own model class.

What differs from pneumarm's piston model (docs/identify.md, "The reference rig"):
- valve: a 5/3 proportional valve whose spool is a second-order system, with a null
  offset, an overlap per side, a smooth (quadratic) opening curve past each overlap,
  supply and exhaust metering edges of different conductances, leakage across the lands;
- flow: the ISO 6358-1:2013 form with its own critical ratio b and subsonic index m per
  rig (pneumarm: b = 0.3, m = 0.5), linear over the last 0.5 % of pressure drop;
- chambers: mass and energy balance with wall heat transfer (temperature states);
- friction: an exponential Stribeck curve plus viscous friction, exact stiction by an
  implicit (set-valued) friction step; end stops as stiff spring-dampers;
- the loop: a delay on the sensor side (position and pressures sampled late) and on the
  command side, sampling jitter, sensor noise and quantisation, timestamps from a clock
  read at each sample and accumulated in floating point;
- integrator: fixed steps, RK4 for the valve and chambers, split at every command
  switch, the piston by a semi-implicit step with the friction solved implicitly.

Units are SI unless a name says otherwise. Only the geometry, the supply and the gas are
pneumarm's config/robot.yaml (what a rig engineer measures or reads off the drawings).
"""

import csv
import json
import math
import random

# ----- what the rig shares with config/robot.yaml: geometry, supply, gas -----
AREA_M2 = 8.04e-4                 # 32 mm bore (Table 1)
STROKE_M = 3.62e-4 / 8.04e-4      # swept volume / area
DEAD_VOLUME_A_M3 = 1.5e-5
DEAD_VOLUME_B_M3 = 1.5e-5
SUPPLY_PA = 6.0e5                 # absolute
EXHAUST_PA = 1.01325e5
SUPPLY_T_K = 293.15
GAS_R = 286.9                     # J/(kg K)
GAMMA = 1.4
MAX_COMMAND_V = 5.0               # the valve's command range is -5..+5 V
P0_PA = 3.85e5                    # pneumarm's Table 1 P0 (flow gain counterpart only)

# pneumarm's valve convention, used only to express the truth in its units
PNEUMARM_SONIC_CONDUCTANCE = 5.911e-8   # m3/(s Pa), config/robot.yaml
PNEUMARM_CRITICAL_RATIO = 0.30          # config/robot.yaml
PNEUMARM_SPOOL_HZ = 100.0               # config/robot.yaml, first order
PNEUMARM_LEAK_SUPPLY = 3.0e-10          # m3/(s Pa), config/robot.yaml's leaks
PNEUMARM_LEAK_EXHAUST = 4.0806e-10
ISO_RHO0 = 1.185                        # kg/m3 at 293.15 K (ISO 8778)
ISO_T0 = 293.15

CONTROL_PERIOD_S = 0.0018
LAMINAR_RATIO = 0.995

# the prior the study draws rigs from (uniform in each range; stated in docs/identify.md).
# Assumptions: ranges about config/robot.yaml's values (dead zone 5 %, F_c 25 N, F_s 40 N,
# C_f 266.55 N s/m) as wide as the spread between valves and seals of one catalogue
# class; the delays those of a PC in the loop with a field bus on the sensor side
PRIOR = {
    "supply_conductance_scale": (0.75, 1.3),   # supply edges' C / pneumarm's 5.911e-8
    "exhaust_to_supply": (0.85, 1.2),      # exhaust edges' C / supply edges'
    "critical_ratio": (0.25, 0.4),         # ISO 6358 b (pneumarm: 0.30)
    "subsonic_index": (0.45, 0.6),         # ISO 6358-1:2013 m (pneumarm: 0.5)
    "overlap_pos": (0.035, 0.065),         # P->A and B->R overlap, fraction of spool stroke
    "overlap_neg": (0.035, 0.065),         # P->B and A->R overlap
    "null_offset_v": (-0.05, 0.05),        # the command at which the spool is centred [V]
    "knee_half_width": (0.004, 0.01),      # the opening curve's quadratic blend, spool fraction
    "leak_supply": (0.004, 0.006),         # leak conductance / supply edge's
    "leak_exhaust": (0.006, 0.008),        # leak conductance / supply edge's
    "spool_hz": (110.0, 160.0),            # second-order spool natural frequency [Hz]
    "spool_zeta": (0.6, 0.9),              # its damping ratio [-]
    "coulomb_n": (15.0, 35.0),
    "static_excess_n": (5.0, 20.0),
    "stribeck_velocity_m_per_s": (0.005, 0.03),
    "viscous_n_s_per_m": (180.0, 400.0),
    "wall_heat_w_per_m2_k": (10.0, 50.0),
    "sensor_delay_s": (2.0e-3, 7.0e-3),
    "command_delay_s": (0.0, 2.0e-3),
}
MASSES_KG = (86.5, 134.0, 180.5)


def draw_rig(index, seed):
    """The rig `index` of the study `seed`: each parameter uniform in PRIOR, the masses in turn."""
    rng = random.Random(1000003 * seed + index)
    rig = {name: rng.uniform(lo, hi) for name, (lo, hi) in PRIOR.items()}
    rig["mass_kg"] = MASSES_KG[index % len(MASSES_KG)]
    rig["end_stop_stiffness_n_per_m"] = 5.0e6
    rig["end_stop_damping_n_s_per_m"] = 3.0e3
    return rig


# the rig's differences from pneumarm's piston model that the cross-check can remove,
# one at a time (`near_class(rig, parts)`; the ablation of docs/identify.md, "The
# reference rig"): each part's values those of pneumarm's config/robot.yaml
NEAR_PARTS = {
    "spool": dict(spool_order=1, spool_hz=100.0),           # first order, 100 Hz
    "knee": dict(knee_half_width=1e-4),                      # a sharp opening at the overlap
    "flow": dict(critical_ratio=0.3, subsonic_index=0.5),    # pneumarm's ISO b and m
    "edges": dict(exhaust_to_supply=1.0,                     # equal edges, pneumarm's leaks
                  leak_supply=PNEUMARM_LEAK_SUPPLY / PNEUMARM_SONIC_CONDUCTANCE,
                  leak_exhaust=PNEUMARM_LEAK_EXHAUST / PNEUMARM_SONIC_CONDUCTANCE),
    "null": dict(null_offset_v=0.0),                         # the spool centred at 0 V
    "gas": dict(wall_heat_w_per_m2_k=0.0, thermo="polytropic"),  # polytropic, no wall heat
    "stribeck": dict(static_excess_n=0.0),                   # F_s = F_c: no Stribeck curve
}


def near_class(rig, parts=tuple(NEAR_PARTS)):
    """The rig moved next to pneumarm's own model class in `parts` (NEAR_PARTS' names;
    all of them by default): its flow law's b and m, equal edges, a sharp opening, no
    null offset, a first-order 100 Hz spool, pneumarm's leaks, polytropic gas, no
    Stribeck excess. What still differs with all parts: the friction law and its
    integration, the sensor-side delay, jitter, noise and the integrator."""
    near = dict(rig)
    for part in parts:
        if part not in NEAR_PARTS:
            raise ValueError(f"near_class: unknown part {part!r} (one of {', '.join(NEAR_PARTS)})")
        near.update(NEAR_PARTS[part])
    return near


# ----- flow through one metering edge -----
def orifice_flow(rig, conductance, p_up, t_up, p_down):
    """Mass flow [kg/s] through an edge of sonic conductance C [m3/(s Pa)] from p_up to
    p_down (negative when p_down > p_up: reverse flow), the ISO 6358-1:2013 form with the
    rig's own critical ratio b and subsonic index m, linear in the pressure drop over
    its last 0.5 % (a laminar end; the square root's slope is infinite at no drop)."""
    if p_down > p_up:
        return -orifice_flow(rig, conductance, p_down, t_up, p_up)
    b, m = rig["critical_ratio"], rig["subsonic_index"]
    k = conductance * p_up * ISO_RHO0 * math.sqrt(ISO_T0 / t_up)
    r = p_down / p_up
    if r <= b:
        return k
    if r <= LAMINAR_RATIO:
        return k * (1.0 - ((r - b) / (1.0 - b)) ** 2) ** m
    psi_l = (1.0 - ((LAMINAR_RATIO - b) / (1.0 - b)) ** 2) ** m
    return k * psi_l * (1.0 - r) / (1.0 - LAMINAR_RATIO)


def smooth_ramp(s, w):
    """0 below -w, s above w, a quadratic blend between: the edge's opening past its overlap."""
    if s <= -w:
        return 0.0
    if s >= w:
        return s
    return (s + w) * (s + w) / (4.0 * w)


def edge_openings(rig, spool):
    """Normalised openings (0..1) of the positive side (P->A, B->R) and the negative side."""
    w = rig["knee_half_width"]
    pos = smooth_ramp(spool - rig["overlap_pos"], w) / (1.0 - rig["overlap_pos"])
    neg = smooth_ramp(-spool - rig["overlap_neg"], w) / (1.0 - rig["overlap_neg"])
    return min(pos, 1.0), min(neg, 1.0)


def volumes(y_m):
    return DEAD_VOLUME_A_M3 + AREA_M2 * y_m, DEAD_VOLUME_B_M3 + AREA_M2 * (STROKE_M - y_m)


def wall_area_m2(volume_m3):
    bore = 2.0 * math.sqrt(AREA_M2 / math.pi)
    return 2.0 * AREA_M2 + math.pi * bore * volume_m3 / AREA_M2


def chamber_flows(rig, spool, pa, ta, pb, tb):
    """Net mass flow into A and B [kg/s], the enthalpy flow in per cp [kg K/s] of each."""
    a_s = rig["supply_conductance_scale"] * PNEUMARM_SONIC_CONDUCTANCE
    a_e = a_s * rig["exhaust_to_supply"]
    leak_s = rig["leak_supply"] * a_s
    leak_e = rig["leak_exhaust"] * a_s
    pos, neg = edge_openings(rig, spool)
    out = []
    for p, t, supply_open, exhaust_open in ((pa, ta, pos, neg), (pb, tb, neg, pos)):
        q_in = orifice_flow(rig, leak_s + a_s * supply_open, SUPPLY_PA, SUPPLY_T_K if p < SUPPLY_PA else t, p)
        q_out = orifice_flow(rig, leak_e + a_e * exhaust_open, p, t if p > EXHAUST_PA else SUPPLY_T_K,
                             EXHAUST_PA)
        # the gas's temperature where it comes from: supply or exhaust side, or the chamber
        h_in = q_in * (SUPPLY_T_K if q_in > 0.0 else t)
        h_out = -q_out * (t if q_out > 0.0 else SUPPLY_T_K)
        out.append((q_in - q_out, h_in + h_out))
    return out


class State:
    """The rig's state: spool (x, x'), chambers (p, T, and the integrated mass for the
    self-check), piston (y, v)."""

    def __init__(self, y_m, pa, pb):
        self.spool = 0.0
        self.spool_rate = 0.0
        self.pa, self.pb = pa, pb
        self.ta, self.tb = SUPPLY_T_K, SUPPLY_T_K
        va, vb = volumes(y_m)
        self.ma = pa * va / (GAS_R * SUPPLY_T_K)    # integrated from the flows only
        self.mb = pb * vb / (GAS_R * SUPPLY_T_K)
        self.y, self.v = y_m, 0.0


def pneumatic_rates(rig, spool_ref, x, xd, pa, ta, pb, tb, y, v):
    """Time derivatives of (x, x', pa, Ta, pb, Tb, ma, mb) with the piston at y moving at v."""
    wn = 2.0 * math.pi * rig["spool_hz"]
    if rig.get("spool_order", 2) == 1:      # a first-order spool (the cross-check's, not the prior's)
        xd = wn * (spool_ref - x)
        xdd = 0.0
    else:
        xdd = wn * wn * (spool_ref - x) - 2.0 * rig["spool_zeta"] * wn * xd
    spool = max(-1.0, min(1.0, x))
    if rig.get("thermo", "energy") == "polytropic":
        ta = SUPPLY_T_K * (pa / P0_PA) ** ((GAMMA - 1.0) / GAMMA)
        tb = SUPPLY_T_K * (pb / P0_PA) ** ((GAMMA - 1.0) / GAMMA)
    (qa, ha), (qb, hb) = chamber_flows(rig, spool, pa, ta, pb, tb)
    va, vb = volumes(y)
    rates = [xd, xdd]
    for p, t, vol, dvol, q, hq in ((pa, ta, va, AREA_M2 * v, qa, ha), (pb, tb, vb, -AREA_M2 * v, qb, hb)):
        if rig.get("thermo", "energy") == "polytropic":
            # the cross-check's adiabatic process (not the prior's): the gas at the
            # temperature of an isentrope through (P0, supply temperature), whatever flows in
            dp = GAMMA * (GAS_R * t * q - p * dvol) / vol
            dt = 0.0
        else:
            heat = rig["wall_heat_w_per_m2_k"] * wall_area_m2(vol) * (SUPPLY_T_K - t)
            # energy: d(p V)/dt / (gamma - 1) = cp (sum of T q over the ports) - p dV/dt + heat
            dp = (GAMMA * GAS_R * hq + (GAMMA - 1.0) * heat - GAMMA * p * dvol) / vol
            m = p * vol / (GAS_R * t)
            dt = t * (dp / p + dvol / vol - q / m)
        rates += [dp, dt]
    rates += [qa, qb]
    return rates


def advance_pneumatics(rig, s, spool_ref, h, y0, v):
    """RK4 over h of the valve and the chambers, the piston moving from y0 at v."""
    x0 = [s.spool, s.spool_rate, s.pa, s.ta, s.pb, s.tb, s.ma, s.mb]

    def f(tau, x):
        return pneumatic_rates(rig, spool_ref, x[0], x[1], x[2], x[3], x[4], x[5], y0 + v * tau, v)

    k1 = f(0.0, x0)
    k2 = f(0.5 * h, [a + 0.5 * h * b for a, b in zip(x0, k1)])
    k3 = f(0.5 * h, [a + 0.5 * h * b for a, b in zip(x0, k2)])
    k4 = f(h, [a + h * b for a, b in zip(x0, k3)])
    x = [a + h / 6.0 * (b + 2.0 * c + 2.0 * d + e) for a, b, c, d, e in zip(x0, k1, k2, k3, k4)]
    s.spool, s.spool_rate, s.pa, s.ta, s.pb, s.tb, s.ma, s.mb = x


def friction_level_n(rig, speed):
    """The dry friction's level at a sliding speed: exponential Stribeck curve [N]."""
    fc, fs = rig["coulomb_n"], rig["coulomb_n"] + rig["static_excess_n"]
    return fc + (fs - fc) * math.exp(-speed / rig["stribeck_velocity_m_per_s"])


def advance_piston(rig, s, h):
    """The piston's velocity over h, friction implicit: stuck while the other forces stay
    below the breakaway (set-valued dry friction), the viscous term implicit too."""
    m = rig["mass_kg"]
    force = AREA_M2 * (s.pa - s.pb)
    if s.y < 0.0:
        force += -rig["end_stop_stiffness_n_per_m"] * s.y - rig["end_stop_damping_n_s_per_m"] * s.v
    elif s.y > STROKE_M:
        force -= rig["end_stop_stiffness_n_per_m"] * (s.y - STROKE_M) + rig["end_stop_damping_n_s_per_m"] * s.v
    z = m * s.v + h * force
    level = friction_level_n(rig, abs(s.v))
    if abs(z) <= h * level:
        return 0.0
    return (z - math.copysign(h * level, z)) / (m + h * rig["viscous_n_s_per_m"])


def step(rig, s, spool_ref, h):
    """One fixed step of the rig: the piston's velocity first, then the chambers along
    the piston's path y0 + v t (so the chambers' volumes are the piston's exactly)."""
    if h <= 0.0:
        return
    v = advance_piston(rig, s, h)
    advance_pneumatics(rig, s, spool_ref, h, s.y, v)
    s.y += h * v
    s.v = v


def prbs_doublet(seed, bits, low_v, high_v):
    """A multi-level doublet PRBS [V]: each bit of random sign and a random level in
    [low_v, high_v], followed by its negative. The levels matter: under a binary PRBS the
    valve is seen at two openings only, where a larger dead zone and a larger flow gain
    give the same flow, so the two trade against each other along a ridge."""
    rng = random.Random(seed)
    out = []
    for _ in range(bits):
        b = (1.0 if rng.random() < 0.5 else -1.0) * rng.uniform(low_v, high_v)
        out += [b, -b]
    return out


# the excitation's PRBS bit unless a log says otherwise [s] (simulate's, write_truth's;
# a truth.json written before the bit was recorded is of this bit)
DEFAULT_BIT_S = 0.04


def simulate(rig, duration_s, seed, steps_per_period=4, check_mass=False, bit_s=DEFAULT_BIT_S):
    """Runs the rig's closed loop for duration_s; returns the log's rows and, with
    check_mass, the chambers' largest mass-balance error (relative) over the run.

    The loop: at each sample instant t_k = k T + jitter the controller reads position
    and pressures as they were sensor_delay_s earlier (noise, quantisation), computes
    u = PRBS + k_hold (y_mid - y), and the command reaches the valve command_delay_s
    later. Excitation: 0.5 s at rest, then a multi-level doublet PRBS of 0.3..0.9 V with
    bit_s bits (40 ms by default) under a position hold of 1 V/m with an integral of
    2 V/(m s) (the hold cancels the valve's asymmetry, which a proportional hold alone lets drift by tens of
    millimetres; the piston stays within about 50 mm of mid-stroke). With 40 ms bits the
    piston slides below about 50 mm/s, within 1-3 of the prior's Stribeck velocities; with
    100 ms bits it reaches 0.25-0.4 m/s and stays within about 70 mm of mid-stroke: the
    steady sliding that tells the viscous friction from the Stribeck curve.
    """
    rng = random.Random(seed)
    T = CONTROL_PERIOD_S
    h = T / steps_per_period
    n = int(round(duration_s / T))
    jitter_s = 15e-6
    hold_v_per_m = 1.0
    hold_integral_v_per_m_s = 2.0
    if not 2 * T <= bit_s <= 1.0:
        raise ValueError(f"simulate: bit_s {bit_s} s outside [{2 * T}, 1] s")
    bit_rows = int(round(bit_s / T))
    prbs = prbs_doublet(seed + 7, n // bit_rows + 2, 0.3, 0.9)
    y_noise_m, y_res_m = 3.0e-6, 5.0e-6
    p_noise_pa, p_res_pa = 400.0, 10.0e5 / 4096.0
    d_sensor, d_cmd = rig["sensor_delay_s"], rig["command_delay_s"]

    # equilibrium of the closed valve: the leaks' balance, the same in both chambers
    p_rest = rest_pressure(rig)
    s = State(0.5 * STROKE_M, p_rest, p_rest)
    history = [(0.0, s.y, s.pa, s.pb)]     # the true signals at every step, for the sensors
    t_now = 0.0
    pending = []                           # commands on their way to the valve
    samples = [k * T + max(-4 * jitter_s, min(4 * jitter_s, rng.gauss(0.0, jitter_s))) for k in range(n)]
    samples[0] = 0.0
    rows = []
    clock_s = 0.0
    last_sample = 0.0
    worst_mass = 0.0
    spool_ref = 0.0
    hi = 0                                 # history index for the sensor look-up
    integral_m_s = 0.0                     # the hold's integral of the position error
    for k in range(n):
        # integrate up to the sample instant, splitting the steps at valve command arrivals
        t_target = samples[k]
        while t_now < t_target - 1e-12:
            t_end = min(t_now + h, t_target)
            while pending and pending[0][0] <= t_end:
                t_switch, ref = pending.pop(0)
                step(rig, s, spool_ref, t_switch - t_now)
                t_now = max(t_now, t_switch)
                spool_ref = ref
            step(rig, s, spool_ref, t_end - t_now)
            t_now = t_end
            history.append((t_now, s.y, s.pa, s.pb))
            if check_mass:
                va, vb = volumes(s.y)
                for p, t, vol, m in ((s.pa, s.ta, va, s.ma), (s.pb, s.tb, vb, s.mb)):
                    worst_mass = max(worst_mass, abs(p * vol / (GAS_R * t) - m) / m)
        # the sensors: the signals at t - d_sensor, interpolated between steps
        t_seen = max(0.0, t_target - d_sensor)
        while hi + 1 < len(history) and history[hi + 1][0] <= t_seen:
            hi += 1
        a = history[hi]
        b = history[min(hi + 1, len(history) - 1)]
        w = 0.0 if b[0] <= a[0] else (t_seen - a[0]) / (b[0] - a[0])
        y_true = a[1] + w * (b[1] - a[1])
        pa_true = a[2] + w * (b[2] - a[2])
        pb_true = a[3] + w * (b[3] - a[3])
        y_meas = round((y_true + rng.gauss(0.0, y_noise_m)) / y_res_m) * y_res_m
        pa_meas = round((pa_true + rng.gauss(0.0, p_noise_pa)) / p_res_pa) * p_res_pa
        pb_meas = round((pb_true + rng.gauss(0.0, p_noise_pa)) / p_res_pa) * p_res_pa
        # the controller
        t_nominal = k * T
        bit = prbs[(k - int(round(0.5 / T))) // bit_rows] if t_nominal >= 0.5 else 0.0
        error_m = 0.5 * STROKE_M - y_meas
        integral_m_s += error_m * T
        u = bit + hold_v_per_m * error_m + hold_integral_v_per_m_s * integral_m_s
        u = max(-MAX_COMMAND_V, min(MAX_COMMAND_V, u))
        ref = max(-1.0, min(1.0, (u - rig["null_offset_v"]) / MAX_COMMAND_V))
        pending.append((t_target + d_cmd, ref))
        # the logger: a clock of 1 us read at the sample, its intervals summed in floating point
        if k > 0:
            clock_s += round((t_target - last_sample) * 1e6) * 1e-6
        last_sample = t_target
        rows.append((clock_s, u, y_meas, pa_meas, pb_meas, rig["mass_kg"], y_true))
        # keep the history short: the sensors never look back more than the delay
        if hi > 4096:
            del history[: hi - 16]
            hi = 16
    return rows, worst_mass


def rest_pressure(rig):
    """The closed valve's equilibrium: supply leak into a chamber = its exhaust leak (bisection)."""
    lo, hi = EXHAUST_PA, SUPPLY_PA
    a_s = rig["supply_conductance_scale"] * PNEUMARM_SONIC_CONDUCTANCE
    for _ in range(80):
        p = 0.5 * (lo + hi)
        net = orifice_flow(rig, rig["leak_supply"] * a_s, SUPPLY_PA, SUPPLY_T_K, p) - orifice_flow(
            rig, rig["leak_exhaust"] * a_s, p, SUPPLY_T_K, EXHAUST_PA)
        lo, hi = (p, hi) if net > 0.0 else (lo, p)
    return 0.5 * (lo + hi)


def write_log(path, rows):
    """The log in the columns `pneumarm identify` reads (t [s], u [V], y [m], p1, p2 [Pa],
    mE_steiner [kg]), and the true position beside them for the reader."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "u", "y", "p1", "p2", "mE_steiner", "y_true"])
        for t, u, y, pa, pb, m, yt in rows:
            w.writerow([f"{t:.6f}", f"{u:.6g}", f"{y:.6f}", f"{pa:.1f}", f"{pb:.1f}", f"{m:g}",
                        f"{yt:.9f}"])


# ----- the truth in pneumarm's piston model's terms -----
def iso_psi(ratio, b, m=0.5):
    if ratio <= b:
        return 1.0
    u = 1.0 - ((ratio - b) / (1.0 - b)) ** 2
    return math.sqrt(u) if m == 0.5 else u ** m


def orifice_gain(rig, c_supply, c_exhaust, p_pa):
    """The mean of the supply edge's (supply -> p) and the exhaust edge's (p -> exhaust)
    mass flow per unit opening [kg/s], the rig's flow law."""
    return 0.5 * (orifice_flow(rig, c_supply, SUPPLY_PA, SUPPLY_T_K, p_pa) +
                  orifice_flow(rig, c_exhaust, p_pa, SUPPLY_T_K, EXHAUST_PA))


def truth(rig, p_op_pa=P0_PA, law=None):
    """The rig's parameters that have a counterpart in pneumarm's piston model, each with
    how it maps (`exact` or `approximate` and why); the flow gain compared at the
    chambers' operating pressure p_op_pa (the log's mean), against pneumarm's law with
    `law` = (b, m) (a fit that identified them; default its profile's 0.3 and 0.5)."""
    pn_b, pn_m = law if law else (PNEUMARM_CRITICAL_RATIO, 0.5)
    u0_frac = rig["null_offset_v"] / MAX_COMMAND_V
    dz_pos = rig["overlap_pos"] + u0_frac
    dz_neg = rig["overlap_neg"] - u0_frac
    a_s = rig["supply_conductance_scale"] * PNEUMARM_SONIC_CONDUCTANCE
    # flow gain per unit of spool travel just past the overlap, at P0, mean of both sides' edges
    rig_gain = orifice_gain(rig, a_s, a_s * rig["exhaust_to_supply"], p_op_pa) / (
        1.0 - 0.5 * (rig["overlap_pos"] + rig["overlap_neg"]))
    k_iso = PNEUMARM_SONIC_CONDUCTANCE * ISO_RHO0 * math.sqrt(ISO_T0 / SUPPLY_T_K)
    pn_gain = k_iso * 0.5 * (SUPPLY_PA * iso_psi(p_op_pa / SUPPLY_PA, pn_b, pn_m) +
                             p_op_pa * iso_psi(EXHAUST_PA / p_op_pa, pn_b, pn_m)) / (
        1.0 - 0.5 * (dz_pos + dz_neg))
    # each edge on its own, for a fit with the exhaust edges' ratio free: the supply
    # edges' gain over pneumarm's supply edge's, and the exhaust edges' over pneumarm's
    # exhaust edge's relative to that
    rig_supply = orifice_flow(rig, a_s, SUPPLY_PA, SUPPLY_T_K, p_op_pa)
    rig_exhaust = orifice_flow(rig, a_s * rig["exhaust_to_supply"], p_op_pa, SUPPLY_T_K, EXHAUST_PA)
    pn_supply = k_iso * SUPPLY_PA * iso_psi(p_op_pa / SUPPLY_PA, pn_b, pn_m)
    pn_exhaust = k_iso * p_op_pa * iso_psi(EXHAUST_PA / p_op_pa, pn_b, pn_m)
    overlap_rig = 1.0 - 0.5 * (rig["overlap_pos"] + rig["overlap_neg"])
    overlap_pn = 1.0 - 0.5 * (dz_pos + dz_neg)
    supply_scale = (rig_supply / overlap_rig) / (pn_supply / overlap_pn)
    exhaust_scale = (rig_exhaust / overlap_rig) / (pn_exhaust / overlap_pn)
    # the spool's low-frequency lag beyond pneumarm's first-order spool acts as a delay
    order2 = rig.get("spool_order", 2) == 2
    spool_lag = (2.0 * rig["spool_zeta"] if order2 else 1.0) / (2.0 * math.pi * rig["spool_hz"]) - 1.0 / (
        2.0 * math.pi * PNEUMARM_SPOOL_HZ)
    loop = rig["sensor_delay_s"] + rig["command_delay_s"]
    return {
        "dead_zone_positive_fraction": {
            "value": dz_pos, "maps": "exact",
            "how": "overlap_pos + null_offset_v / 5 V: where the P->A edge's linear opening "
                   "starts, in the command's fraction (pneumarm's valve has no null offset)"},
        "dead_zone_negative_fraction": {
            "value": dz_neg, "maps": "exact",
            "how": "overlap_neg - null_offset_v / 5 V"},
        "overlap_positive_fraction": {"value": rig["overlap_pos"], "maps": "exact",
                                      "how": "the valve's own overlap, about its null"},
        "overlap_negative_fraction": {"value": rig["overlap_neg"], "maps": "exact",
                                      "how": "the valve's own overlap, about its null"},
        "null_offset_v": {"value": rig["null_offset_v"], "maps": "exact", "how": "the spool's null"},
        "flow_gain_scale": {
            "value": rig_gain / pn_gain, "maps": "approximate",
            "how": "the mean of the supply and exhaust edges' flow gain just past the overlap at "
                   "the log's mean chamber pressure over pneumarm's at the same dead zones; the flow laws differ in shape "
                   "(the rig's b and m against 0.3 and 0.5), the edges in conductance, the opening in its knee"},
        "supply_flow_gain_scale": {
            "value": supply_scale, "maps": "approximate",
            "how": "with the exhaust edges' ratio in the fit: the supply edges' flow gain just past the "
                   "overlap at the log's mean chamber pressure over pneumarm's supply edge's (the flow "
                   "laws differ in shape)"},
        "exhaust_edge_ratio": {
            "value": exhaust_scale / supply_scale, "maps": "approximate",
            "how": "the exhaust edges' flow gain over pneumarm's exhaust edge's, relative to the supply "
                   "edges' scale (the conductance ratio exhaust_to_supply, through the rig's own flow law)",
            "conductance_ratio": rig["exhaust_to_supply"]},
        "leak_supply_scale": {
            "value": rig["leak_supply"] / (PNEUMARM_LEAK_SUPPLY / PNEUMARM_SONIC_CONDUCTANCE),
            "maps": "approximate",
            "how": "the supply leak's share of the supply edge's conductance over config/robot.yaml's "
                   "(0.51 %); pneumarm's leak is that share of its fitted supply edge, whose scale is "
                   "the edge's flow gain, not its conductance (the flow laws differ in shape)"},
        "leak_exhaust_scale": {
            "value": rig["leak_exhaust"] / (PNEUMARM_LEAK_EXHAUST / PNEUMARM_SONIC_CONDUCTANCE),
            "maps": "approximate",
            "how": "the exhaust leak's share of the supply edge's conductance over config/robot.yaml's "
                   "(0.69 %), as the supply leak's"},
        "coulomb_n": {"value": rig["coulomb_n"], "maps": "exact",
                      "how": "the sliding friction's limit at high speed"},
        "static_excess_n": {"value": rig["static_excess_n"], "maps": "exact",
                            "how": "breakaway minus Coulomb; the Stribeck curve's shape "
                                   "(exponential, its own velocity) differs"},
        "static_n": {"value": rig["coulomb_n"] + rig["static_excess_n"], "maps": "exact",
                     "how": "breakaway force"},
        "viscous_n_s_per_m": {"value": rig["viscous_n_s_per_m"], "maps": "exact", "how": "C_f"},
        "subsonic_index": {"value": rig["subsonic_index"], "maps": "exact",
                           "how": "ISO 6358-1:2013 m of every edge"},
        "critical_pressure_ratio": {"value": rig["critical_ratio"], "maps": "exact",
                                    "how": "ISO 6358 b of every edge"},
        "loop_delay_s": {
            "value": loop + spool_lag, "maps": "approximate",
            "how": "sensor_delay_s + command_delay_s (in a log, a sensor-side delay of all "
                   "sensors is a command-side one: exact) plus the second-order spool's "
                   "low-frequency lag 2 zeta / w_n beyond pneumarm's first-order 1 / (2 pi 100 Hz) "
                   "(approximate)",
            "loop_only_s": loop, "spool_lag_beyond_pneumarm_s": spool_lag},
    }


def mean_pressure_pa(rows):
    """The chambers' mean measured pressure over a log's rows."""
    return sum(r[3] + r[4] for r in rows) / (2.0 * len(rows))


def write_truth(path, rig, seed, rows, bit_s=DEFAULT_BIT_S):
    """The rig's draw, the log's excitation (its PRBS bit, simulate's bit_s [s]) and its
    truth in pneumarm's terms, as JSON."""
    p_op = mean_pressure_pa(rows)
    with open(path, "w") as f:
        json.dump({"rig": rig, "seed": seed, "bit_s": bit_s, "operating_pressure_pa": p_op,
                   "truth": truth(rig, p_op)}, f, indent=1)
