# Helpers shared by the workflow modules: config validation and path resolution.
from dronego.config import check_consistency, data_source, validate_config
from dronego.retrieve import manifest_entries

ROOT = workflow.basedir

validate_config(config, os.path.join(ROOT, "workflow", "schemas", "config.schema.yaml"))

check_consistency(config, ROOT)
DATA_SOURCE = data_source(config, ROOT)


def project_path(path):
    """A config path, resolved relative to the project root unless absolute (or a URL)."""
    if path is None or path.startswith(("http://", "https://")) or os.path.isabs(path):
        return path
    return os.path.join(ROOT, path)


MIRROR = project_path(config["data"]["mirror"])


def dataset_available(role):
    """Whether an optional dataset (land outline, contours) is configured for this source."""
    if DATA_SOURCE == "mirror":
        return len(manifest_entries(MIRROR, role)) > 0
    return config["data"]["download"][role] is not None


def field_inputs(wildcards):
    """Inputs of build_field: the datasets this source provides."""
    inputs = {
        "elevation": rules.retrieve_elevation.output[0],
        "roads": rules.retrieve_roads.output[0],
        "destinations": project_path(config["destinations"]),
    }
    if dataset_available("land"):
        inputs["land"] = "resources/data/land"
    if dataset_available("contours"):
        inputs["contours"] = "resources/data/contours"
    return inputs


def fleet_inputs(wildcards):
    """The four fleet tables of the config, as named inputs (drones, bays, packages, container)."""
    return {
        name: project_path(config["fleet"][name])
        for name in ("drones", "bays", "packages", "container")
    }


EXPERIMENTS = list(config["walks"]["experiments"])


def shard_count(experiment):
    """Shards of one experiment per base: walkers_per_base split into walkers_per_shard."""
    settings = config["walks"]["experiments"][experiment]
    return -(-settings["walkers_per_base"] // settings["walkers_per_shard"])


def base_ids():
    """The bases chosen by cluster_bases (a checkpoint: known once it has run)."""
    import pandas as pd

    table = pd.read_csv(checkpoints.cluster_bases.get().output.bases)
    return [int(b) for b in table["base"]]


def experiment_shards(wildcards):
    """Every walk shard of an experiment, all bases."""
    return [
        f"results/walks/{wildcards.experiment}/{base}/shard_{shard}.parquet"
        for base in base_ids()
        for shard in range(shard_count(wildcards.experiment))
    ]


def report_data(wildcards):
    """The raw-input folders whose provenance.json the report lists."""
    folders = ["resources/data/elevation", "resources/data/roads"]
    return folders + [f"resources/data/{r}" for r in ("land", "contours") if dataset_available(r)]


def report_manifest(wildcards):
    """The mirror's MANIFEST.csv when the data come from the mirror."""
    return [os.path.join(MIRROR, "MANIFEST.csv")] if DATA_SOURCE == "mirror" else []


def first_batch(wildcards):
    """The walk shards of the learning experiment from one base."""
    experiment = config["learning"]["experiment"]
    return [
        f"results/walks/{experiment}/{wildcards.base}/shard_{shard}.parquet"
        for shard in range(shard_count(experiment))
    ]
