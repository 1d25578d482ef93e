"""The examples of docs/examples/python run as a user runs them (the interpreter of
these tests, from the source tree) and print what they say."""

import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "docs" / "examples" / "python"


def run_example(name, *args):
    result = subprocess.run([sys.executable, str(EXAMPLES / name), *args], cwd=SOURCE_DIR,
                            capture_output=True, text=True, env=dict(os.environ, MPLBACKEND="Agg"))
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_own_controller_beats_spva_on_tracking_and_draws_the_figure(tmp):
    figure = tmp / "own.png"
    # 24 s: Table 2's first two moves of joint 1
    out = run_example("own_controller.py", "--out", str(figure), "--duration", "24")
    rows = dict(re.findall(r"^(SPVA(?: \+ velocity feed-forward)?)\s+([\d.]+) mm", out, re.M))
    assert set(rows) == {"SPVA", "SPVA + velocity feed-forward"}, out
    # the feed-forward carries the reference's velocity: less tracking error than SPVA
    assert float(rows["SPVA + velocity feed-forward"]) < float(rows["SPVA"]), out
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_parameter_study_prints_one_row_per_case():
    out = run_example("parameter_study.py")
    rows = re.findall(r"^(spva|ppva)\s+([\d.]+)\s+([\d.]+) V\s+([\d.]+) mm$", out, re.M)
    assert len(rows) == 8, out
    assert {r[0] for r in rows} == {"spva", "ppva"}


def test_identify_and_run_writes_a_profile_and_runs_on_it(tmp):
    out = run_example("identify_and_run.py", "--out", str(tmp / "identified"),
                      "--log-duration", "12", "--duration", "24")
    profile = (tmp / "identified" / "robot_identified.yaml").read_text()
    assert "pneumatics:" in profile and "controller_design:" in profile
    assert "loop_delay_s" in out
    runs = re.findall(r"tracking max\s+([\d.]+) mm, steady state max\s+([\d.]+) mm", out)
    assert len(runs) == 2, out
    # the profile fitted to a log of config/robot.yaml tracks as that profile does
    # (2.40 against 2.41 mm over 60 s from a 30 s log when written)
    assert abs(float(runs[0][0]) - float(runs[1][0])) < 0.1 * float(runs[0][0]), out
