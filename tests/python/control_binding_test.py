"""pneumarm.gains, pneumarm.PvaController and pneumarm.Sample: the library's design at
one mass (as `pneumarm gains --json`), the experiment's own PVA stepped by hand."""

import json
import math
import subprocess

import pytest

import pneumarm
from conftest import CLI, EXPERIMENTS


def test_gains_are_the_command_lines():
    cli = json.loads(subprocess.run([str(CLI), "gains", "--mass", "134", "--json"],
                                    check=True, capture_output=True, text=True).stdout)
    g = pneumarm.gains(134.0)
    for key in ("b0", "a1", "a2", "kp", "kv", "ka"):
        assert g[key] == cli[key], key
    assert [[p.real, p.imag] for p in g["poles"]] == cli["poles"]
    # DESIGN.md: k_p = 17.9 V/m at 134 kg
    assert g["kp"] == pytest.approx(17.9, abs=0.1)
    with pytest.raises(pneumarm.InputError, match="mass 0.5 kg"):
        pneumarm.gains(0.5)


def test_the_pva_of_an_experiment_is_its_spva_or_ppva():
    spva = pneumarm.PvaController.from_experiment(
        pneumarm.load_experiment(str(EXPERIMENTS / "mass_86_5_spva.yaml")))
    ppva = pneumarm.PvaController.from_experiment(
        pneumarm.load_experiment(str(EXPERIMENTS / "mass_86_5_ppva.yaml")))
    assert (spva.mode, ppva.mode) == ("spva", "ppva")
    assert spva.nominal_mass_kg == 134.0
    assert spva.period_s == 0.0018
    # after reset the gains are the nominal ones, eq. 12 at 134 kg
    assert spva.gains == pytest.approx(spva.design_gains(134.0))
    # the pair's damping is the paper's 0.5
    upper = spva.poles[0]
    assert -upper.real / abs(upper) == pytest.approx(0.5)
    with pytest.raises(pneumarm.InputError, match="open_loop"):
        pneumarm.PvaController.from_experiment(
            pneumarm.load_experiment(str(EXPERIMENTS / "open_loop_steps.yaml")))


def test_a_pva_stepped_by_hand_follows_eq_6():
    ppva = pneumarm.PvaController.from_experiment(
        pneumarm.load_experiment(str(EXPERIMENTS / "variable_ppva.yaml")))
    # at rest on a still reference 1 mm short of it: u = kp e (then the dead-zone inverse)
    u = ppva.step(t_s=0.0, y_m=0.224, y_d_m=0.225, mass_kg=180.5)
    gains = ppva.design_gains(180.5)
    assert ppva.gains == pytest.approx(gains)
    assert ppva.gain_mass_kg == 180.5
    assert ppva.u_pva_v == pytest.approx(gains["kp"] * 1e-3)
    assert u > ppva.u_pva_v  # the dead-zone inverse adds its offset
    assert ppva.last_gains() == pytest.approx((gains["kp"], gains["kv"], gains["ka"]))
    with pytest.raises(RuntimeError, match="reset"):
        ppva(pneumarm.Sample(t_s=0.0, piston_position_m=0.2))


def test_a_sample_of_its_own_holds_its_values():
    s = pneumarm.Sample(t_s=1.5, piston_position_m=0.2, pressure_a_pa=4e5, q4_rad=2.817)
    assert (s.t_s, s.piston_position_m, s.pressure_a_pa, s.pressure_b_pa) == (1.5, 0.2, 4e5, 0.0)
    assert s.q4_rad == 2.817 and math.isnan(s.external_mass_kg)
    with pytest.raises(AttributeError):
        s.t_s = 2.0
    assert s.copy().piston_position_m == 0.2
