"""Bad input raises ValueError naming the key and the value as the command line does;
missing files raise OSError."""

import numpy as np
import pytest

import critvel


def test_a_layer_names_the_key_and_value():
    # The trusted domain of a case file's layer (docs/input-ranges.md), with its message.
    for nu in (0.5, 0.4995):
        with pytest.raises(ValueError, match=r"poisson_ratio = 0\.(5|4995): outside the range critvel accepts, 0 to 0\.499 \(docs/input-ranges\.md\)") as e:
            critvel.Layer(2.0, 30e6, nu, 2000.0)
        assert (e.value.key, e.value.value) == ("poisson_ratio", nu)
    assert critvel.Layer(2.0, 30e6, 0.499, 2000.0).poisson_ratio == 0.499
    with pytest.raises(ValueError, match=r"youngs_modulus = 100: outside the range critvel accepts, 1000 to 1e12 Pa"):
        critvel.Layer(2.0, 100.0, 0.3, 2000.0)
    with pytest.raises(ValueError, match="density = -1") as e:
        critvel.HalfSpace(75e6, 0.4, -1.0)
    assert e.value.key == "density"
    with pytest.raises(ValueError, match="thickness = 0"):
        critvel.Layer(0.0, 30e6, 0.3, 2000.0)
    with pytest.raises(ValueError, match="not both"):
        critvel.Layer(1.0, 30e6, 0.3, 2000.0, shear_wave_speed=100.0)


def test_a_track_names_the_key_and_value():
    with pytest.raises(ValueError, match=r"BallastedTrack: rail_mass = -1: must be a finite number > 0") as e:
        critvel.BallastedTrack.thesis_table_4_1(rail_mass=-1.0)
    assert (e.value.key, e.value.value) == ("rail_mass", -1.0)
    with pytest.raises(ValueError, match=r"SlabTrack\.slab_height is missing"):
        critvel.SlabTrack(rail_bending_stiffness=12.9e6, rail_mass=120.0, railpad_stiffness=5e8,
                          slab_youngs_modulus=30e9, slab_density=2500.0, half_width=1.25)
    with pytest.raises(TypeError):
        critvel.BallastedTrack.thesis_table_4_1(colour=1.0)


def test_a_soil_needs_its_half_space_last(profile3):
    with pytest.raises(ValueError, match="half-space"):
        critvel.Soil([critvel.Layer(2.0, 30e6, 0.35, 2000.0)])
    with pytest.raises(ValueError, match="empty"):
        critvel.Soil([])


def test_method_options_and_grids_are_checked(profile3):
    track = critvel.BallastedTrack.thesis_table_4_1()
    with pytest.raises(ValueError, match="strictly increasing"):
        critvel.critical_speed(profile3, track, frequencies=[1.0, 5.0, 5.0])
    with pytest.raises(ValueError, match="modes = 0"):
        critvel.critical_speed(profile3, track, modes=0)
    with pytest.raises(ValueError, match="formulation"):
        critvel.critical_speed(profile3, track, formulation="fast")
    with pytest.raises(TypeError):
        critvel.critical_speed(profile3, "ballasted")


def test_case_files_give_the_command_lines_errors(tmp_path, examples):
    with pytest.raises(FileNotFoundError, match="cannot read case file"):
        critvel.speed(tmp_path / "missing.toml")
    text = (examples / "profile3-ballasted.toml").read_text().replace(
        "poisson_ratio = 0.35", "poisson_ratio = 0.5", 1
    )
    case = tmp_path / "bad.toml"
    case.write_text(text)
    with pytest.raises(ValueError, match=r"soil\.layers\[1\]\.poisson_ratio = 0\.5: outside the range") as e:
        critvel.speed(case)
    assert e.value.value == 0.5
    with pytest.raises(ValueError, match="soil.layers"):
        critvel.run(case, out=tmp_path / "out")
    assert not (tmp_path / "out").exists()
    with pytest.raises(ValueError, match='command = "spped"'):
        critvel.run(examples / "profile3-ballasted.toml", command="spped")


def test_numerical_failures_have_their_own_exception():
    assert issubclass(critvel.NumericalError, RuntimeError)
    assert not issubclass(critvel.NumericalError, ValueError)


def test_a_train_and_a_bed_check_their_values():
    with pytest.raises(ValueError, match="load"):
        critvel.Train([(0.0, -1.0)])
    with pytest.raises(ValueError, match="stiffness"):
        critvel.WinklerFoundation(-1.0)
    with pytest.raises(ValueError, match="coach_length"):
        critvel.Train.x2000(coach_length=0.0)
    with pytest.raises(ValueError, match=r"daf\.speeds\[2\]"):
        critvel.daf(critvel.WinklerFoundation(40e6), critvel.BeamTrack(rail_bending_stiffness=12.9e6, rail_mass=610.0),
                    speeds=np.array([10.0, -1.0]))
