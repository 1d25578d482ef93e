"""reproduce, sweep, identify, inertia from Python: the same library calls and results
as the commands of the same names."""

import json
import math
import subprocess

import numpy as np
import pytest

import pneumarm
from conftest import CLI, EXPERIMENTS, SOURCE_DIR


def cli_json(*args):
    return json.loads(subprocess.run([str(CLI), *args], check=True, capture_output=True,
                                     text=True).stdout)


def test_inertia_is_the_command_lines():
    ours = pneumarm.inertia()
    assert ours == cli_json("inertia", "--json")
    # the Steiner law holds where its assumptions do (DESIGN.md's third job)
    assert ours["max_rel_error"] < 1e-3


def test_sweep_gives_results_csvs_columns(tmp):
    results = pneumarm.sweep(SOURCE_DIR / "config" / "sweeps" / "smoke.yaml", jobs=2)
    subprocess.run([str(CLI), "sweep", str(SOURCE_DIR / "config/sweeps/smoke.yaml"), "--out",
                    str(tmp / "smoke"), "--jobs", "2"], check=True, capture_output=True)
    with open(tmp / "smoke" / "results.csv") as f:
        header = f.readline().strip().split(",")
    assert list(results) == header
    assert list(results["index"]) == list(range(8))
    assert list(results["controller.type"]) == ["spva"] * 4 + ["ppva"] * 4
    table = np.genfromtxt(tmp / "smoke" / "results.csv", delimiter=",", names=True,
                          dtype=None, encoding=None)
    for column in ("steady_state_max_mm", "tracking_max_mm", "chattering_v_per_s"):
        np.testing.assert_array_equal(results[column], table[column], column)
    assert all(e == "" for e in results["error"])


def test_identify_a_run_as_the_command_line_identifies_its_log(tmp):
    run = pneumarm.run(EXPERIMENTS / "excitation_prbs_134.yaml")
    run.save(tmp / "prbs")
    cli = cli_json("identify", str(tmp / "prbs" / "log.csv"), "--json")
    ours = pneumarm.identify(tmp / "prbs" / "log.csv")
    assert ours["report"] == cli
    # the same from the Run (its log written and read back exactly)
    from_run = pneumarm.identify(run)
    assert from_run["report"]["linear_model"] == cli["linear_model"]
    assert "flow_gain_kg_per_s_v" in ours["profile"]
    with pytest.raises(pneumarm.InputError, match="model"):
        pneumarm.identify(run, model="quadratic")


def test_reproduce_runs_the_papers_experiments_as_run_does(tmp):
    # the nine files, shortened to 12 s (Table 2's first move of joint 1 ends at 12 s)
    folder = tmp / "experiments"
    folder.mkdir()
    for source in [*EXPERIMENTS.glob("mass_*.yaml"), *EXPERIMENTS.glob("variable_*.yaml")]:
        text = source.read_text()
        assert "duration_s: 60" in text, source
        (folder / source.name).write_text(text.replace("duration_s: 60", "duration_s: 12"))
    r = pneumarm.reproduce(experiments=folder, jobs=2, out=tmp / "out", seeds=1)
    assert len(r["runs"]) == 9
    assert (tmp / "out" / "table3.json").exists()
    single = pneumarm.run(folder / "mass_134_spva.yaml")
    assert r["runs"]["mass_134_spva"].log.tobytes() == single.log.tobytes()
    assert r["runs"]["mass_134_spva"].metrics == single.metrics
    assert "SPVA" in r["report"] and r["wall_time_s"] > 0
    assert len(r["table3"]) >= 1


def short_copies(folder, duration_s):
    """The paper's nine experiment files in ``folder``, their 60 s cut to ``duration_s``."""
    folder.mkdir()
    for source in sorted(EXPERIMENTS.glob("mass_*.yaml")) + sorted(EXPERIMENTS.glob("variable_*.yaml")):
        (folder / source.name).write_text(
            source.read_text().replace("duration_s: 60", "duration_s: %g" % duration_s))
    return folder


def test_reproduce_on_another_robot_profile_is_the_command_lines(tmp):
    folder = short_copies(tmp / "experiments", 0.5)
    rig = SOURCE_DIR / "config" / "robot_rig.yaml"
    # two seeds, given to both: the comparison of the seeds' means
    r = pneumarm.reproduce(experiments=folder, jobs=2, out=tmp / "out", robot=rig, seeds=2)
    subprocess.run([str(CLI), "reproduce", "--jobs", "2", "--experiments", str(folder), "--robot",
                    str(rig), "--seeds", "2", "--out", str(tmp / "cli")], check=True,
                   capture_output=True)
    assert "mean over 2 noise seeds" in r["comparison"]
    # the folder the command writes, the rig's runs and the comparison included
    assert (tmp / "out" / "profiles.txt").read_text() == r["comparison"]
    assert r["comparison"] == (tmp / "cli" / "profiles.txt").read_text()
    assert "nominal / robot_rig / paper" in r["comparison"]
    assert (tmp / "out" / "rig" / "table3.json").exists()
    assert (tmp / "out" / "rig" / "report.txt").read_text() == r["rig"]["report"]
    assert len(r["rig"]["runs"]) == len(r["runs"])
    # a rig run is the experiment run on that profile; the profiles differ (the rig's
    # valve command is delayed), so do the runs
    e = pneumarm.load_experiment(folder / "mass_134_ppva.yaml")
    e.robot = rig
    rig_run = r["rig"]["runs"]["mass_134_ppva"]
    assert rig_run.log.tobytes() == pneumarm.run(e).log.tobytes()
    assert rig_run.log.tobytes() != r["runs"]["mass_134_ppva"].log.tobytes()
    assert r["rig"]["table3"] != r["table3"]
    # without a profile there is no rig part
    assert "rig" not in pneumarm.reproduce(experiments=folder, jobs=2, seeds=1)


def test_reproduce_renders_the_variable_mass_ppva_run_as_the_command_line(tmp):
    folder = short_copies(tmp / "experiments", 0.5)
    r = pneumarm.reproduce(experiments=folder, jobs=2, out=tmp / "out", video=True, seeds=1)
    video = (tmp / "out" / "variable_ppva.mp4").read_bytes()
    assert video[4:8] == b"ftyp"  # an MP4 (ISO base media) file
    subprocess.run([str(CLI), "reproduce", "--jobs", "2", "--experiments", str(folder), "--video",
                    "--seeds", "1", "--out", str(tmp / "cli")], check=True, capture_output=True)
    assert video == (tmp / "cli" / "variable_ppva.mp4").read_bytes()
    assert len(r["runs"]) == 9
    # the video needs the folder; and it renders the variable-mass PPVA run only: both
    # refused before any run, nothing written
    with pytest.raises(pneumarm.InputError, match="out"):
        pneumarm.reproduce(experiments=folder, video=True)
    other = folder / "variable_ppva.yaml"
    other.write_text(other.read_text().replace("type: ppva", "type: spva"))
    with pytest.raises(pneumarm.InputError, match="video renders the variable-mass PPVA run"):
        pneumarm.reproduce(experiments=folder, out=tmp / "refused", video=True)
    assert not (tmp / "refused").exists()
    with pytest.raises(pneumarm.InputError, match="missing.yaml"):
        pneumarm.reproduce(experiments=folder, out=tmp / "refused", robot=tmp / "missing.yaml")
    assert not (tmp / "refused").exists()


def test_identify_prints_and_writes_what_the_command_line_does(tmp):
    e = pneumarm.load_experiment(EXPERIMENTS / "excitation_prbs_134.yaml")
    e.duration_s = 8
    pneumarm.run(e).save(tmp / "prbs")
    log = tmp / "prbs" / "log.csv"
    printed = subprocess.run([str(CLI), "identify", str(log), "--robot-out", str(tmp / "frag.yaml")],
                             check=True, capture_output=True, text=True).stdout
    ours = pneumarm.identify(log)
    assert ours["text"] == printed
    assert ours["profile"] == (tmp / "frag.yaml").read_text()
    # the log is checked as the command checks it, before any fit: the piston model
    # needs the chamber pressures
    (tmp / "no_pressures.csv").write_text(
        "".join(",".join(row.split(",")[:5]) + "\n" for row in log.read_text().splitlines()))
    with pytest.raises(pneumarm.InputError, match="no columns 'p1' and 'p2'"):
        pneumarm.identify(tmp / "no_pressures.csv", model="piston")


def test_identify_takes_the_command_lines_options(tmp):
    # --validate and --time-tolerance give the command line's report; the piston fit's
    # choices are checked by name before any work, as the command checks them
    e = pneumarm.load_experiment(EXPERIMENTS / "excitation_prbs_134.yaml")
    e.duration_s = 6
    pneumarm.run(e).save(tmp / "a")
    e.seed = e.seed + 1
    pneumarm.run(e).save(tmp / "b")
    a, b = tmp / "a" / "log.csv", tmp / "b" / "log.csv"
    cli = cli_json("identify", str(a), "--validate", str(b), "--time-tolerance", "0.2", "--json")
    ours = pneumarm.identify(a, validate=b, time_tolerance=0.2)
    assert ours["report"] == cli
    assert "validate" in ours["report"]
    assert ours["report"] != pneumarm.identify(a)["report"]
    with pytest.raises(pneumarm.InputError, match="friction"):
        pneumarm.identify(a, model="piston", friction_from="bearings")
    with pytest.raises(pneumarm.InputError, match="spool_mass"):
        pneumarm.identify(a, model="piston", optional=["spool_mass"])


def test_compare_is_the_command_lines_sequence(tmp):
    # two laws on two rigs of the smoke sweep's 3 s move: the library's sequence writes
    # the folder the command writes
    (tmp / "rigs.yaml").write_text(
        "base: %s\ndesign: latin_hypercube\ncases: 2\nseed: 5\nparameters:\n"
        "  - {path: seed, range: [1, 100], integer: true}\n"
        % (SOURCE_DIR / "config" / "sweeps" / "smoke_base.yaml"))
    (tmp / "small.yaml").write_text(
        "rigs: rigs.yaml\ntrace_case: 0\ncontrollers: [{type: spva}, {type: ppva}]\n")
    r = pneumarm.compare(tmp / "small.yaml", tmp / "out", jobs=1)
    subprocess.run([str(CLI), "compare", str(tmp / "small.yaml"), "--jobs", "1", "--out",
                    str(tmp / "cli")], check=True, capture_output=True)
    assert (tmp / "out" / "comparison.md").read_text() == "# small\n" + r["markdown"]
    for f in ("comparison.json", "pairwise.csv", "distributions.csv"):
        assert (tmp / "out" / f).read_text() == (tmp / "cli" / f).read_text(), f
    assert r["summary"].startswith("small: 2 controllers on 2 rigs")
    with pytest.raises(pneumarm.InputError):
        pneumarm.compare(tmp / "small.yaml", tmp / "slurm", slurm=True)
