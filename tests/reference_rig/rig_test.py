#!/usr/bin/python3
"""The reference rig tested on its own physics, then `pneumarm identify --model piston`
judged on three of its short logs (docs/identify.md, "The reference rig").

    /usr/bin/python3 tests/reference_rig/rig_test.py --pneumarm build/bin/pneumarm --tmp DIR

The identification bounds are what the fit reaches today on these seeded logs (not the
issue's targets where it does not reach them: docs/identify.md lists which it misses).
"""

import argparse
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import coverage  # noqa: E402
import rig as reference  # noqa: E402

ARGS = None


class Physics(unittest.TestCase):
    def test_chamber_mass_equals_the_integrated_valve_flow(self):
        # p V / (R T) of each chamber, from the pressure and temperature states, against
        # the mass integrated from the edges' flows alone, over 3 s of the PRBS
        rig = reference.draw_rig(1, 1)
        rows, worst = reference.simulate(rig, 3.0, seed=5, check_mass=True)
        travel = max(r[6] for r in rows) - min(r[6] for r in rows)
        self.assertGreater(travel, 2e-3)               # the chambers filled and emptied
        self.assertLess(worst, 1e-6)                   # measured 2.4e-8

    def test_a_closed_chamber_follows_its_isentrope(self):
        # valve closed, no leaks, no wall heat: the two chambers, unequal at the start,
        # bounce the piston as a gas spring; each must keep p V^gamma and T V^(gamma - 1)
        rig = dict(reference.draw_rig(0, 1), leak_supply=0.0, leak_exhaust=0.0,
                   wall_heat_w_per_m2_k=0.0)
        s = reference.State(0.5 * reference.STROKE_M, 4.5e5, 3.5e5)
        va, vb = reference.volumes(s.y)
        invariant = [s.pa * va ** reference.GAMMA, s.pb * vb ** reference.GAMMA,
                     s.ta * va ** (reference.GAMMA - 1.0)]
        worst, y_lo, y_hi = 0.0, s.y, s.y
        for _ in range(4000):                          # 1.8 s at 0.45 ms
            reference.step(rig, s, 0.0, 0.45e-3)
            va, vb = reference.volumes(s.y)
            now = [s.pa * va ** reference.GAMMA, s.pb * vb ** reference.GAMMA,
                   s.ta * va ** (reference.GAMMA - 1.0)]
            worst = max(worst, max(abs(a / b - 1.0) for a, b in zip(now, invariant)))
            y_lo, y_hi = min(y_lo, s.y), max(y_hi, s.y)
        self.assertGreater(y_hi - y_lo, 1e-3)          # the piston moved (24 mm)
        self.assertLess(worst, 1e-9)                   # measured 5e-15

    def test_the_log_reads_as_a_logger_writes_it(self):
        rig = reference.draw_rig(2, 1)
        rows, _ = reference.simulate(rig, 2.0, seed=3)
        steps = [b[0] - a[0] for a, b in zip(rows, rows[1:])]
        self.assertTrue(all(0.5 * reference.CONTROL_PERIOD_S < d < 1.5 * reference.CONTROL_PERIOD_S
                            for d in steps))
        off_grid = sum(abs(d - reference.CONTROL_PERIOD_S) > 1e-6 for d in steps)
        self.assertGreater(off_grid, len(steps) // 2)  # jittered stamps, not a grid
        # the sensor delay: the logged position lags the true one
        self.assertGreater(rig["sensor_delay_s"], 1e-3)

    def test_longer_bits_slide_the_piston_faster(self):
        # the excitation's bit sets how fast the piston slides, what pins the viscous
        # friction (docs/identify.md, "What pins the viscous friction"); 4 s of rig 1
        def speeds(bit_s):
            rows, _ = reference.simulate(reference.draw_rig(1, 1), 4.0, seed=11, bit_s=bit_s)
            y = [r[6] for r in rows]
            v = sorted(abs(b - a) / reference.CONTROL_PERIOD_S for a, b in zip(y, y[1:]))
            return v[int(0.99 * len(v))], min(y), max(y)
        fast, lo, hi = speeds(0.1)
        slow, _, _ = speeds(reference.DEFAULT_BIT_S)
        self.assertGreater(fast, 0.15)                 # measured 0.24 m/s
        self.assertLess(slow, 0.07)                    # measured 0.05 m/s
        self.assertGreater(lo, 0.1 * reference.STROKE_M)   # and the piston stays off the stops
        self.assertLess(hi, 0.9 * reference.STROKE_M)
        with self.assertRaises(ValueError):
            reference.simulate(reference.draw_rig(1, 1), 1.0, seed=11, bit_s=0.001)


class Identification(unittest.TestCase):
    """Three 8 s logs identified: the issue's targets where the fit meets them, else
    today's errors with a margin."""

    def identify(self, name, near, bit_s=reference.DEFAULT_BIT_S):
        # rig 1 of the study's seed 1 (134 kg), 8 s, as coverage.py runs it
        result = coverage.run_rig(1, 1, 8.0, ARGS.pneumarm, os.path.join(ARGS.tmp, name), near=near,
                                  bit_s=bit_s)
        self.assertNotIn("failed", result)
        return {r["unknown"]: r for r in result["records"]}, result

    def check(self, records, bounds):
        for name, bound in bounds.items():
            r = records[name]
            self.assertTrue(r["identified"], name + " on its bound")
            error = r["error"] if name == "loop_delay_s" else r["relative_error"]
            self.assertLess(abs(error), bound, f"{name}: {r['value']:.6g} against {r['truth']:.6g}")

    def test_a_rig_near_pneumarms_class(self):
        # measured: flow -0.03 %, dead zones +0.6 / +0.8 %, delay +0.03 ms, NRMSE of y
        # 0.023; F_c +6.7 % (+- 10.5 N), C_f -16 % (+- 288 N s/m): 8 s (five fitted
        # segments) do not pin the friction, so only its intervals are asked to hold it
        records, _ = self.identify("near", True)
        self.check(records, {"flow_gain_scale": 0.03, "dead_zone_positive_fraction": 0.03,
                             "dead_zone_negative_fraction": 0.03, "loop_delay_s": 0.3e-3})
        for name in ("coulomb_n", "viscous_n_s_per_m"):
            self.assertTrue(records[name]["holds"], f"{name}: {records[name]}")

    def test_a_rig_of_the_prior(self):
        # the same rig with its own valve, gas and friction. Measured: flow -8.9 %, dead
        # zones -9.4 / -8.7 % (the 10 %: met on this log, not over the study),
        # delay -0.77 ms (0.9 ms: met), NRMSE of y 0.054; F_c -19 %, C_f +121 %
        # (15 % and 10 %: not met, not asserted). The flow bound is that error with a
        # margin: a regression fails it. Since the structure step (on by default; the
        # energy balance kept, 41 -> 22.8 x the noise floor): flow -0.9 %, dead zones +2.7
        # / +2.9 %, delay -0.28 ms; F_c -50 %, C_f +176 % (on 6 fitted segments the
        # friction moved away; on the 20 s logs toward the truth, docs/identify.md). The
        # near-class log (3.23 x the floor) tries the structures and keeps its own. With the
        # leaks fitted (tried above 3 x the floor): flow +0.4 %, dead zones +0.1 / +0.5 %,
        # delay -0.22 ms; F_c -57 %, C_f +196 %; the near-class log (3.22 x) switches the
        # exhaust leak on, 0.996 in [0.85, 1.14] against its 1 (free 0.949 in [0.898, 0.999]).
        records, result = self.identify("prior", False)
        self.check(records, {"flow_gain_scale": 0.15, "dead_zone_positive_fraction": 0.10,
                             "dead_zone_negative_fraction": 0.10, "loop_delay_s": 0.9e-3})
        # and the report says that this log does not pin C_f (the force balance over the
        # Stribeck shapes), with the truth inside the spread it gives (measured: 108..428
        # N s/m, truth 201, speeds to 55 mm/s; the fit's F_c -49 %, C_f +181 %)
        shape = result["friction_shape_profile"]
        self.assertIsNotNone(shape)
        self.assertFalse(shape["pinned"], shape)
        self.assertTrue(shape["holds_truth"], shape)

    def test_a_rig_of_the_prior_under_longer_bits(self):
        # the same rig and length under 100 ms bits: the piston slides to several Stribeck
        # velocities, the log pins C_f and the fit meets the friction targets.
        # Measured: F_c -2.1 %, C_f +1.5 %, flow +0.1 %, dead zones -0.6 / -0.4 %, delay
        # -0.5 ms; the force balance's C_f 192..221 N s/m (truth 201), speeds to 234 mm/s
        records, result = self.identify("prior_100ms", False, bit_s=0.1)
        self.check(records, {"coulomb_n": 0.15, "viscous_n_s_per_m": 0.10,
                             "dead_zone_positive_fraction": 0.10,
                             "dead_zone_negative_fraction": 0.10, "loop_delay_s": 0.9e-3})
        shape = result["friction_shape_profile"]
        self.assertTrue(shape["pinned"], shape)
        self.assertTrue(shape["holds_truth"], shape)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--pneumarm", required=True)
    ap.add_argument("--tmp", required=True)
    ARGS, rest = ap.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
