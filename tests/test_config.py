"""Configuration: the schema accepts the shipped configs and names the key of each error."""

from __future__ import annotations

import copy

import pandas as pd
import pytest
import yaml

from dronego.config import (
    EXPERIMENT_KEYS,
    check_consistency,
    data_source,
    resolve_experiments,
    resolved_config,
    validate_config,
)
from dronego.errors import ConfigError

from helpers import dry_run, job_counts, write_yaml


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


def test_reproduce_config_only_replaces_the_time_limits(root, default, schema):
    # config/reproduce.yaml makes the default run deterministic: valid, and it changes only
    # the planner's, the campaign's and the trade-off pools' iteration limits (and the
    # campaign's horizon, three days), so every other figure is the default's.
    reproduce = yaml.safe_load((root / "config" / "reproduce.yaml").read_text())
    validate_config(merged(default, reproduce), schema)
    assert reproduce == {
        "planner": {"iteration_limit": reproduce["planner"]["iteration_limit"]},
        "campaign": {"iteration_limit": reproduce["campaign"]["iteration_limit"], "hours": 72},
        "tradeoff": {"iteration_limit": reproduce["tradeoff"]["iteration_limit"]},
    }
    assert reproduce["planner"]["iteration_limit"] >= 1
    assert reproduce["campaign"]["iteration_limit"] >= 1
    assert reproduce["tradeoff"]["iteration_limit"] >= 1


def test_defaults_equal_the_model(default):
    field = default["field"]
    assert field["cell_size_m"] == 100 and field["margin_m"] == 2000
    assert field["road_buffer_m"] == 50
    assert field["importance"] == pytest.approx(
        {"motorway": 2.0, "trunk": 3**0.5, "primary": 2**0.5, "secondary": 1.0}
    )
    assert field["crs"].startswith("+proj=aea +lat_0=15 +lon_0=-66.5 +lat_1=8 +lat_2=18")
    assert default["data"]["source"] == "mirror"
    assert default["data"]["mirror"] == "data/puerto-rico"


def test_the_default_data_are_in_the_repository(root, default):
    """The default run reads the Puerto Rico inputs from the checkout, never from a folder
    beside it, and every file the manifest lists is there with its size."""
    assert data_source(default, root) == "mirror"
    folder = (root / default["data"]["mirror"]).resolve()
    assert folder.is_relative_to(root.resolve())
    manifest = pd.read_csv(folder / "MANIFEST.csv")
    assert set(manifest["role"]) == {"elevation_tile", "contours", "land", "roads"}
    for row in manifest.itertuples():
        assert (folder / row.path).stat().st_size == row.bytes, row.path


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
        ({"campaign": {"source": "drone"}}, r"config key campaign\.source: 'drone' is not one of"),
        ({"campaign": {"method": "greedy"}}, r"config key campaign\.method: 'greedy' is not one"),
        ({"campaign": {"hours": 0}}, r"config key campaign\.hours: 0 is less than or equal"),
    ],
)
def test_bad_values_name_the_key(default, schema, override, message):
    with pytest.raises(ConfigError, match=message):
        validate_config(merged(default, override), schema)


def test_campaign_sources_are_one_name_or_a_list(default, schema):
    from dronego.config import campaign_sources

    assert campaign_sources(default) == ["planner", "walk"]
    for source, expected in (("walk", ["walk"]), (["walk", "planner"], ["planner", "walk"])):
        config = merged(default, {"campaign": {"source": source}})
        validate_config(config, schema)
        assert campaign_sources(config) == expected


def test_campaign_walk_experiment_must_run(root, default):
    config = merged(default, {"campaign": {"walk_experiment": "k13"}})
    with pytest.raises(ConfigError, match=r"config key campaign\.walk_experiment: 'k13' is not"):
        check_consistency(config, root)


def test_data_source_auto(tmp_path, default):
    config = merged(default, {"data": {"source": "auto", "mirror": str(tmp_path)}})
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


# --------------------------------------------------------------------------- walk experiments

#: The experiments of config/config.yaml before they were composed from walks.defaults: the
#: resolved settings must stay these, so that the default run's results do not change.
EXPERIMENTS_BEFORE = {
    "preliminary": {
        "model": "preliminary",
        "alpha": 0.2,
        "beta": 0.3,
        "K": 8,
        "decay": 0.5,
        "walkers_per_base": 10000,
        "walkers_per_shard": 5000,
    },
    **{
        name: {
            "model": "modified",
            "alpha": {"mean": 0.5, "variance": 0.7},
            "beta": {"mean": 0.5, "variance": 0.05},
            "K": k,
            "decay": 0.5,
            "walkers_per_base": 10000,
            "walkers_per_shard": 5000,
        }
        for name, k in (("modified", 8), ("k4", 4), ("k12", 12))
    },
}


def test_default_experiments_resolve_to_the_settings_of_before(default):
    resolved = resolve_experiments(default)
    assert resolved == EXPERIMENTS_BEFORE
    assert list(resolved) == default["walks"]["run"] == ["preliminary", "modified", "k4", "k12"]
    for name, settings in resolved.items():  # same keys in the same order
        assert list(settings) == list(EXPERIMENTS_BEFORE[name]) == list(EXPERIMENT_KEYS)
    # Resolution copies: editing a resolved experiment leaves the config alone.
    resolved["modified"]["alpha"]["mean"] = 9.0
    assert default["walks"]["defaults"]["alpha"]["mean"] == 0.5


def test_test_config_sets_small_batches_for_every_experiment(root, default, schema):
    test = yaml.safe_load((root / "config" / "test.yaml").read_text())
    config = merged(default, test)
    validate_config(config, schema)
    resolved = resolve_experiments(config)
    for name, settings in resolved.items():
        assert (settings["walkers_per_base"], settings["walkers_per_shard"]) == (600, 250)
        before = {**EXPERIMENTS_BEFORE[name], "walkers_per_base": 600, "walkers_per_shard": 250}
        assert settings == before


def test_experiments_compose_from_the_defaults(default, schema):
    config = merged(
        default,
        {
            "walks": {
                "defaults": {"decay": 0.8},
                "experiments": {"slow": {"decay": 0.9, "walkers_per_shard": 2500}},
                "run": ["slow", "preliminary"],
            }
        },
    )
    validate_config(config, schema)
    resolved = resolve_experiments(config)
    assert list(resolved) == ["slow", "preliminary"]
    assert resolved["slow"] == {
        **EXPERIMENTS_BEFORE["modified"],
        "decay": 0.9,
        "walkers_per_shard": 2500,
    }
    assert resolved["preliminary"] == {**EXPERIMENTS_BEFORE["preliminary"], "decay": 0.8}
    # Every defined experiment, whether it runs or not, in their order.
    assert list(resolve_experiments(config, run_only=False)) == [
        "preliminary",
        "modified",
        "k4",
        "k12",
        "slow",
    ]


def test_resolved_config_holds_every_experiment_resolved(default):
    out = resolved_config(default)
    assert out["walks"]["experiments"] == EXPERIMENTS_BEFORE
    assert out["walks"]["defaults"] == default["walks"]["defaults"]
    assert default["walks"]["experiments"]["k4"] == {"K": 4}  # the config is not changed


def test_model_and_parameters_must_agree_after_resolution(default):
    # The preliminary model inheriting the defaults' lognormal alpha.
    config = merged(default, {"walks": {"experiments": {"fixed": {"model": "preliminary"}}}})
    config["walks"]["run"] = ["fixed"]
    with pytest.raises(
        ConfigError,
        match=r"config key walks\.defaults\.alpha: experiment 'fixed' uses the preliminary model "
        r"\(walks\.experiments\.fixed\.model\), whose alpha is a number",
    ):
        resolve_experiments(config)
    config = merged(default, {"walks": {"experiments": {"k4": {"beta": 0.3}}}})
    with pytest.raises(ConfigError, match=r"config key walks\.experiments\.k4\.beta: .*modified"):
        resolve_experiments(config)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        (
            {"walks": {"run": ["modified", "k5"]}},
            r"config key walks\.run\[1\]: 'k5' is not an experiment of walks\.experiments "
            r"\(preliminary, modified, k4, k12\)",
        ),
        ({"walks": {"run": []}}, r"config key walks\.run: \[\] should be non-empty"),
        ({"walks": {"run": ["k4", "k4"]}}, r"config key walks\.run: .* non-unique"),
        (
            {"walks": {"experiments": {"k4": {"k": 4}}}},
            r"config key walks\.experiments\.k4: Additional properties .*'k'.*allowed keys",
        ),
        ({"walks": {"experiments": {"k4": {"K": 5}}}}, r"config key walks\.experiments\.k4\.K: 5"),
        (
            {"walks": {"defaults": {"walkers_per_shard": 0}}},
            r"config key walks\.defaults\.walkers_per_shard: 0 is less than",
        ),
        (
            {"walks": {"defaults": {"colour": "red"}}},
            r"config key walks\.defaults: Additional properties .*'colour'",
        ),
    ],
)
def test_bad_experiments_name_the_key(default, schema, override, message):
    with pytest.raises(ConfigError, match=message):
        validate_config(merged(default, override), schema)


def test_defaults_must_give_every_setting(default, schema):
    config = copy.deepcopy(default)
    del config["walks"]["defaults"]["decay"]
    with pytest.raises(ConfigError, match=r"config key walks\.defaults: 'decay' is a required"):
        validate_config(config, schema)


def test_learning_experiment_must_run(root, default):
    config = merged(
        default, {"walks": {"run": ["modified", "k4"]}, "learning": {"experiment": "k12"}}
    )
    with pytest.raises(
        ConfigError,
        match=r"config key learning\.experiment: 'k12' is not one of the experiments that run "
        r"\(walks\.run: modified, k4\)",
    ):
        check_consistency(config, root)


def test_an_override_file_selects_the_experiments_that_run(tmp_path, mirror):
    select = tmp_path / "select.yaml"
    select.write_text(yaml.safe_dump({"walks": {"run": ["modified"]}}))
    result = dry_run(tmp_path / "work", select)
    assert result.returncode == 0, result.stderr[-3000:]
    counts = job_counts(result.stdout + result.stderr)
    # One experiment: one job of each per-experiment rule (the walk shards themselves are known
    # once the bases are, after the cluster_bases checkpoint); the test config runs four.
    for rule in ("collect_walks", "export_best_routes", "combine_routes", "export_missions"):
        assert counts[rule] == 1, counts
    assert "experiment k4" not in result.stdout + result.stderr
    result = dry_run(tmp_path / "default")
    assert result.returncode == 0, result.stderr[-3000:]
    counts = job_counts(result.stdout + result.stderr)
    assert counts["collect_walks"] == counts["combine_routes"] == 4


def test_a_bad_run_name_stops_the_workflow(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"walks": {"run": ["modified", "nosuch"]}}))
    result = dry_run(tmp_path / "work", bad)
    assert result.returncode != 0
    expected = "config key walks.run[1]: 'nosuch' is not an experiment of walks.experiments"
    assert expected in result.stdout + result.stderr  # a dry run reports on stdout


# --------------------------------------------------------------------------- the schema


def schema_nodes(node, path="(schema)"):
    """Every (path, subschema) of the schema that documents a config key: the properties of
    every object, at any depth (``$defs`` included), and the schemas of keys not named in
    advance (``additionalProperties``, list ``items``)."""
    if isinstance(node, list):
        for i, item in enumerate(node):
            yield from schema_nodes(item, f"{path}[{i}]")
        return
    if not isinstance(node, dict):
        return
    for name, sub in node.get("properties", {}).items():
        yield f"{path}.{name}", sub
    for key in ("additionalProperties", "items"):
        if isinstance(node.get(key), dict):
            yield f"{path}.{key}", node[key]
    for key, sub in node.items():
        if key == "properties":
            for name, child in sub.items():
                yield from schema_nodes(child, f"{path}.{name}")
        elif isinstance(sub, dict | list):
            yield from schema_nodes(sub, f"{path}.{key}" if key != "$defs" else "$defs")


def test_every_schema_key_has_a_description(schema):
    tree = yaml.safe_load(schema.read_text())
    assert tree.get("description", "").strip()
    nodes = list(schema_nodes(tree))
    # every key of config/config.yaml is among them (the walk is not vacuous)
    assert {"(schema).walks.defaults", "(schema).walks.run", "$defs.experiment.K"} <= {
        p for p, _ in nodes
    }
    missing = [p for p, sub in nodes if not str(sub.get("description", "")).strip()]
    assert not missing, f"schema keys without a description: {missing}"


# ------------------------------------------------------------- settings checked at start-up


@pytest.mark.parametrize(
    ("override", "message"),
    [
        (
            {"campaign": {"windows": [["18:00", "06:00"]]}},
            r"config key campaign\.windows\[0\]: start 18:00 is not before end 06:00",
        ),
        (
            {"delivery": {"windows": [["09:00", "08:00"]]}},
            r"config key delivery\.windows\[0\]: start 09:00 is not before end 08:00",
        ),
        ({"campaign": {"windows": [["6:61", "18:00"]]}}, r"config key campaign\.windows: '6:61'"),
        ({"campaign": {"timezone": "Mars/Olympus"}}, r"config key campaign\.timezone: unknown"),
        ({"campaign": {"start": "21 Sept"}}, r"config key campaign\.start: '21 Sept' is not"),
        (
            {"walks": {"experiments": {"modified": {"alpha": {"mean": 0, "variance": 1}}}}},
            r"config key walks\.experiments\.modified\.alpha\.mean: 0",
        ),
    ],
)
def test_job_settings_are_checked_from_the_config_alone(root, default, override, message):
    from dronego.settings_check import check_settings

    check_settings(default, root)
    with pytest.raises(ConfigError, match=message):
        check_settings(merged(default, override), root)


def test_a_bad_window_stops_the_workflow_before_any_job(tmp_path):
    """The windows are read by plan_campaign, after the walks and the planner: the dry run
    (which runs no job) must already refuse them, naming the key."""
    bad = write_yaml(tmp_path / "bad.yaml", {"campaign": {"windows": [["18:00", "06:00"]]}})
    result = dry_run(tmp_path / "work", bad)
    assert result.returncode != 0
    output = result.stdout + result.stderr
    assert "config key campaign.windows[0]: start 18:00 is not before end 06:00" in output
    assert "Job stats" not in output
