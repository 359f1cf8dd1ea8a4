"""Bad input is refused before any simulation, naming the key, its value and what is allowed."""
import math
from pathlib import Path

import pytest

from common.config import ConfigError, dumps_toml, from_dict, load_toml, to_dict
from model.rig_params import LEVEL_INTEGRATOR, LEVEL_STEP, RigScenario

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "bearing_rig.toml"


@pytest.mark.parametrize("table, message", [
    ({"bearing": {"geometry": {"D_b_mm": 200.0}}}, r"bearing\.geometry\.D_b_mm = 200\.0.*must be < D_m"),
    ({"bearing": {"geometry": {"N": 2}}}, r"geometry\.N = 2: must be >= 3"),
    ({"bearing": {"geometry": {"alpha_o_deg": 50.0}}}, r"alpha_o_deg = 50\.0.*must be <= 45"),
    ({"bearing": {"geometry": {"alpha_i_deg": -1.0}}}, r"alpha_i_deg = -1\.0.*must be >= 0"),
    ({"bearing": {"geometry": {"u_r_mm": -0.01}}}, r"u_r_mm = -0\.01.*must be >= 0"),
    ({"bearing": {"geometry": {"u_a_mm": -0.1}}}, r"u_a_mm = -0\.1.*must be >= 0"),
    ({"bearing": {"fault": {"W_mm": 40.0}}}, r"fault\.W_mm = 40\.0.*roller pitch"),
    ({"bearing": {"fault": {"H_mm": 20.0}}}, r"fault\.H_mm = 20\.0.*roller radius"),
    ({"bearing": {"fault": {"row": 3}}}, r"fault\.row = 3: must be one of \[1, 2\]"),
    ({"rig": {"speed_kmh": -5.0}}, r"rig\.speed_kmh = -5\.0.*must be >= 0"),
    ({"rig": {"wheel_radius": 0.42}}, r"rig\.wheel_radius = 0\.42: unknown key.*wheel_radius_mm"),
    ({"bearing": {"geometry": {"D_bb_mm": 1.0}}}, r"geometry\.D_bb_mm = 1\.0: unknown key"),
    ({"solver": {"settle_time": 2.0}}, r"solver\.settle_time = 2\.0: must be < end_time"),
    ({"solver": {"level": "fast"}}, r"solver\.level = 'fast': must be one of"),
])
def test_bad_input_refused(table, message):
    with pytest.raises(ConfigError, match=message):
        from_dict(RigScenario, table)


def test_shipped_scenario_file_is_the_embedded_default():
    assert load_toml(RigScenario, SCENARIO) == RigScenario()


def test_shipped_reduced_scenario_runs_the_reduced_level_at_its_converged_step():
    sc = load_toml(RigScenario, SCENARIO.with_name("bearing_rig_reduced.toml"))
    assert sc.solver.level == "reduced" and sc.solver.step == LEVEL_STEP["reduced"]
    assert sc.solver.integrator == LEVEL_INTEGRATOR["reduced"]
    assert sc.solver.step * sc.solver.record_every == pytest.approx(1e-4)     # 10 kHz output as the default
    assert sc.bearing == RigScenario().bearing and sc.rig == RigScenario().rig


def test_resolved_configuration_round_trips_through_toml(tmp_path):
    sc = from_dict(RigScenario, {"bearing": {"fault": {"enabled": True, "position_deg": 12.5}},
                                 "rig": {"speed_kmh": 45.0}})
    path = tmp_path / "resolved.toml"
    path.write_text(dumps_toml(to_dict(sc)))
    back = load_toml(RigScenario, path)
    assert back.bearing.fault.position == pytest.approx(math.radians(12.5))
    assert back.rig.speed == pytest.approx(12.5)
    assert back == sc


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_toml(RigScenario, tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[rig\nspeed_kmh = 3")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_toml(RigScenario, bad)
