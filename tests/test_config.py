"""Configuration: the schema accepts the shipped configs and names the key of each error."""

from __future__ import annotations

import copy

import pytest
import yaml

from dronego.config import check_consistency, data_source, validate_config
from dronego.errors import ConfigError


@pytest.fixture(scope="module")
def default(root):
    return yaml.safe_load((root / "config" / "config.yaml").read_text())


@pytest.fixture(scope="module")
def schema(root):
    return root / "workflow" / "schemas" / "config.schema.yaml"


def merged(base, override):
    out = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merged(out[key], value)
        else:
            out[key] = value
    return out


def test_shipped_configs_are_valid(root, default, schema):
    validate_config(default, schema)
    test = yaml.safe_load((root / "config" / "test.yaml").read_text())
    validate_config(merged(default, test), schema)


def test_defaults_equal_the_model(default):
    field = default["field"]
    assert field["cell_size_m"] == 100 and field["margin_m"] == 2000
    assert field["road_buffer_m"] == 50
    assert field["importance"] == pytest.approx(
        {"motorway": 2.0, "trunk": 3**0.5, "primary": 2**0.5, "secondary": 1.0}
    )
    assert field["crs"].startswith("+proj=aea +lat_0=15 +lon_0=-66.5 +lat_1=8 +lat_2=18")
    assert default["data"]["source"] == "auto"
    assert default["data"]["mirror"] == "../shared/data/puerto-rico"


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ({"field": {"cell_size_m": -5}}, r"config key field\.cell_size_m: -5 is less than"),
        ({"field": {"colour": "red"}}, r"config key field: Additional properties .*'colour'"),
        ({"data": {"source": "ftp"}}, r"config key data\.source: 'ftp' is not one of"),
        ({"region": {"bbox": [-66, 18, -67, 19]}}, r"config key region\.bbox: expected"),
        ({"region": {"bbox": [-66, 18, -65]}}, r"config key region\.bbox: .* too short"),
        ({"data": {"http": {"retries": "3"}}}, r"config key data\.http\.retries: '3' is not"),
        ({"destinations": None}, r"config key destinations: None is not of type 'string'"),
        ({"learning": {"mix": 0}}, r"config key learning\.mix: 0 is less than or equal"),
    ],
)
def test_bad_values_name_the_key(default, schema, override, message):
    with pytest.raises(ConfigError, match=message):
        validate_config(merged(default, override), schema)


def test_data_source_auto(tmp_path, default):
    config = merged(default, {"data": {"mirror": str(tmp_path)}})
    assert data_source(config, "/") == "download"
    (tmp_path / "MANIFEST.csv").write_text("path\n")
    assert data_source(config, "/") == "mirror"
    missing = merged(default, {"data": {"source": "mirror", "mirror": str(tmp_path / "no")}})
    with pytest.raises(ConfigError, match=r"config key data\.mirror"):
        data_source(missing, "/")


def test_learning_experiment_must_be_an_experiment(root, default):
    check_consistency(default, root)
    config = merged(default, {"learning": {"experiment": "nosuch"}})
    with pytest.raises(ConfigError, match=r"config key learning\.experiment: 'nosuch' is not one"):
        check_consistency(config, root)
