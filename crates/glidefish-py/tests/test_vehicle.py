import pickle

import pytest

import glidefish as gf


def test_builtin_attributes_and_fields(glider):
    assert glider.name == "miniature-glider"
    assert "miniature-glider" in gf.Vehicle.builtin_names()
    # Table 5.1 / the vehicle file: exact SI values as parsed
    assert glider.mw_rw3 == 0.006
    assert glider.mass__m1 == 3.88
    assert glider.fields["hydrodynamics.CD0"] == glider.CD0
    info = glider.info("mw_rw3")
    assert info["provenance"] == "identified" and info["si_unit"] == "kg*m"


def test_toml_round_trip_and_file(glider, tmp_path):
    again = gf.Vehicle.from_toml(glider.to_toml())
    assert again == glider and again.fields == glider.fields
    p = tmp_path / "g.toml"
    p.write_text(glider.to_toml())
    assert gf.Vehicle.from_file(str(p)).fields == glider.fields


def test_replace_is_a_validated_copy(glider):
    v = glider.replace(mw_rw3="6.1 g*m", CD0=0.5)
    assert v.mw_rw3 == pytest.approx(0.0061, rel=0, abs=1e-15)  # 6.1 g*m written back with 10 digits
    assert v.CD0 == 0.5 and glider.CD0 != 0.5
    assert v.replace(actuators__tail__max="50deg").info("actuators.tail.max")["si_value"] == pytest.approx(50 * 3.141592653589793 / 180, abs=1e-12)


def test_pickle_is_the_file_text(glider):
    assert pickle.loads(pickle.dumps(glider)) == glider


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"no_such_field": 1.0}, "no_such_field"),
        ({"max": 1.0}, "several fields"),
        ({"mass__m1": "3.9 s"}, "mass.m1"),
        ({"mass__m1": -4.0}, "m1"),
        ({"mass__m1": "heavy"}, "mass.m1"),
        ({"mass__m1": float("nan")}, "mass.m1"),
    ],
)
def test_bad_vehicle_fields_are_value_errors_naming_the_field(glider, kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        glider.replace(**kwargs)


def test_bad_files_and_names():
    with pytest.raises(ValueError, match="name: no built-in vehicle"):
        gf.Vehicle.builtin("nope")
    with pytest.raises(ValueError, match=r"<string>:2: vehicle.name"):
        gf.Vehicle.from_toml("[vehicle]\nname = 1\n")
    with pytest.raises(ValueError, match="path"):
        gf.Vehicle.from_file("/no/such/file.toml")
