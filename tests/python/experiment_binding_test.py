"""pneumarm.Experiment's keys are the schema's (visited, not listed): read and set by
their names with the reader's checks (InputError naming the key, the experiment left as
it was), the run resolved again; save() writes them by the one writer and reads back
to the same run."""

import pytest

import pneumarm
from conftest import EXAMPLE_PLUGIN, EXPERIMENTS, SOURCE_DIR


def load(name="mass_134_spva"):
    return pneumarm.load_experiment(str(EXPERIMENTS / (name + ".yaml")))


def test_the_keys_read_as_the_file_and_the_profile_have_them():
    e = load()
    assert (e.name, e.mass_case, e.duration_s, e.control_period_s) == (
        "mass_134_spva", "134", 60.0, 0.0018)
    assert e.controller.type == "spva" and e.controller.nominal_mass_kg == 134.0
    assert isinstance(e.seed, int)
    # the profile's keys under e.robot: config/robot.yaml's 5 % dead zone
    assert e.robot.pneumatics.valve.dead_zone_fraction == 0.05
    assert e.robot_file.name == "robot.yaml"
    info = {k["path"]: k for k in e.keys()}
    assert info["duration_s"]["unit"] == "s"
    assert info["controller.nominal_mass_kg"]["min"] == 10.0
    assert "controller" in dir(e) and "nominal_mass_kg" in dir(e.controller)
    with pytest.raises(AttributeError, match="not a key"):
        e.no_such_key


def test_setting_a_key_resolves_the_run_again():
    e = load()
    e.duration_s = 5
    run = pneumarm.run(e)
    assert len(run.log) == round(5 / 0.0018) + 1
    e.robot.pneumatics.valve.dead_zone_fraction = 0.06
    assert e.robot.pneumatics.valve.dead_zone_fraction == 0.06
    assert pneumarm.run(e).log.tobytes() != run.log.tobytes()


def test_a_value_out_of_range_is_an_input_error_naming_the_key_and_changes_nothing():
    e = load()
    with pytest.raises(pneumarm.InputError, match="duration_s"):
        e.duration_s = -1.0
    with pytest.raises(pneumarm.InputError, match="controller.nominal_mass_kg"):
        e.controller.nominal_mass_kg = 5.0
    with pytest.raises(pneumarm.InputError, match="dead_zone_fraction"):
        e.robot.pneumatics.valve.dead_zone_fraction = 2.0
    with pytest.raises(pneumarm.InputError, match="controller.type"):
        e.controller.type = "fuzzy"
    assert (e.duration_s, e.controller.nominal_mass_kg, e.controller.type) == (60.0, 134.0, "spva")
    assert e.robot.pneumatics.valve.dead_zone_fraction == 0.05


def test_save_writes_what_reads_back_to_the_same_run(tmp):
    e = load("variable_ppva")
    e.duration_s = 4
    e.controller.nominal_mass_kg = 120
    e.save(tmp / "edited.yaml")
    again = pneumarm.load_experiment(str(tmp / "edited.yaml"))
    assert {k["path"]: k["value"] for k in again.keys()} == {k["path"]: k["value"] for k in e.keys()}
    assert pneumarm.run(again).log.tobytes() == pneumarm.run(e).log.tobytes()
    # the profile's edits go with the profile written beside it
    e.robot.pneumatics.valve.dead_zone_fraction = 0.045
    e.save(tmp / "edited2.yaml", robot_path=tmp / "robot2.yaml")
    again = pneumarm.load_experiment(str(tmp / "edited2.yaml"))
    assert again.robot.pneumatics.valve.dead_zone_fraction == 0.045
    assert pneumarm.run(again).log.tobytes() == pneumarm.run(e).log.tobytes()


def test_another_profile_by_path():
    e = load()
    rig = e.with_robot(SOURCE_DIR / "config" / "robot_rig.yaml")
    assert rig.robot_file.name == "robot_rig.yaml" and e.robot_file.name == "robot.yaml"
    e.robot = str(SOURCE_DIR / "config" / "robot_rig.yaml")
    assert e.robot_file.name == "robot_rig.yaml"


def test_the_p_to_b_dead_zone_follows_as_in_the_file_and_as_set_on_the_command_line(tmp):
    # config/robot.yaml gives no dead_zone_negative_fraction: the valve is symmetric, its
    # P->B overlap the dead_zone_fraction, also when that is set
    e = load()
    valve = e.robot.pneumatics.valve
    e.robot.pneumatics.valve.dead_zone_fraction = 0.08
    assert valve.dead_zone_negative_fraction == 0.08
    # the profile written with that key, read by the reader: the same profile and run
    text = (SOURCE_DIR / "config" / "robot.yaml").read_text()
    assert "dead_zone_negative_fraction" not in text
    (tmp / "robot.yaml").write_text(
        text.replace("dead_zone_fraction: 0.05", "dead_zone_fraction: 0.08", 1))
    in_file = pneumarm.load_experiment(str(EXPERIMENTS / "mass_134_spva.yaml")).with_robot(
        tmp / "robot.yaml")
    assert {k["path"]: k["value"] for k in in_file.robot.keys()} == {
        k["path"]: k["value"] for k in e.robot.keys()}
    e.duration_s = in_file.duration_s = 2
    assert pneumarm.run(e).log.tobytes() == pneumarm.run(in_file).log.tobytes()
    # saved, the profile still follows; given, the key no longer does
    e.save(tmp / "saved.yaml", robot_path=tmp / "saved_robot.yaml")
    assert "dead_zone_negative_fraction" not in (tmp / "saved_robot.yaml").read_text()
    e.robot.pneumatics.valve.dead_zone_negative_fraction = 0.03
    e.robot.pneumatics.valve.dead_zone_fraction = 0.06
    assert (valve.dead_zone_fraction, valve.dead_zone_negative_fraction) == (0.06, 0.03)
    e.save(tmp / "saved2.yaml", robot_path=tmp / "saved_robot2.yaml")
    again = pneumarm.load_experiment(str(tmp / "saved2.yaml"))
    assert again.robot.pneumatics.valve.dead_zone_negative_fraction == 0.03


def plugin_experiment(tmp, params="{gain_scale: 1}"):
    """mass_134_ppva.yaml, 0.5 s, with the example plugin's law in place of ppva."""
    text = (EXPERIMENTS / "mass_134_ppva.yaml").read_text()
    text = text.replace("duration_s: 60", "duration_s: 0.5").replace(
        "  type: ppva\n", "  type: plugin\n  library: %s\n  params: %s\n" % (EXAMPLE_PLUGIN, params))
    path = tmp / ("plugin_%d.yaml" % len(list(tmp.iterdir())))
    path.write_text(text)
    return pneumarm.load_experiment(str(path))


def test_a_plugins_parameters_are_read_and_set_by_their_names_as_its_library_declares_them(tmp):
    e = plugin_experiment(tmp)
    # the file's value, and the library's default for the one the file leaves out
    assert e.controller.params.gain_scale == 1.0
    assert e.controller.params.feedforward_scale == 1.0
    assert sorted(dir(e.controller.params)) == ["feedforward_scale", "gain_scale"]
    info = {k["path"]: k for k in e.controller.params.keys()}
    assert info["controller.params.gain_scale"]["min"] == 0.25
    assert info["controller.params.gain_scale"]["max"] == 4.0
    assert "pva_ff" in info["controller.params.gain_scale"]["range_reason"]
    nominal = pneumarm.run(e).log.tobytes()
    # set from Python: the run of the file that says so, byte for byte (--set's path)
    e.controller.params.gain_scale = 2
    assert e.controller.params.gain_scale == 2.0
    doubled = plugin_experiment(tmp, "{gain_scale: 2}")
    assert pneumarm.run(e).log.tobytes() == pneumarm.run(doubled).log.tobytes() != nominal
    # and saved with the document
    e.save(tmp / "saved.yaml")
    assert pneumarm.load_experiment(str(tmp / "saved.yaml")).controller.params.gain_scale == 2.0


def test_a_plugin_parameter_the_library_does_not_declare_or_out_of_its_range_is_refused(tmp):
    e = plugin_experiment(tmp)
    # an unknown name: one InputError naming the file, the path and the declared names
    with pytest.raises(pneumarm.InputError) as refused:
        e.controller.params.no_such = 1
    message = str(refused.value)
    assert message.startswith(str(e.file) + ": controller.params.no_such: ")
    assert "gain_scale, feedforward_scale" in message and message.count(str(e.file)) == 1
    with pytest.raises(AttributeError, match="controller.params.no_such"):
        e.controller.params.no_such
    # a value outside the declared range, as the reader says it
    with pytest.raises(pneumarm.InputError, match=r"controller.params.gain_scale: expected a "
                                                  r"number in \[0.25, 4\]"):
        e.controller.params.gain_scale = 9
    assert e.controller.params.gain_scale == 1.0
    # a law that is no plugin has none
    spva = load()
    with pytest.raises(AttributeError, match="only a plugin controller"):
        spva.controller.params
