# Helpers shared by the workflow modules: config validation, the resolved walk experiments,
# wildcard constraints, path resolution and the input and params functions of several rules.
# Rules pass each job only the config keys its script reads, so that editing another key does
# not rerun it (Snakemake's params rerun trigger).
import re

from dronego.campaign.filmed import filmed_paths
from dronego.config import (
    campaign_sources,
    check_consistency,
    data_source,
    resolve_experiments,
    validate_config,
)
from dronego.data.retrieve import manifest_entries
from dronego.tradeoff.settings import system_params
from dronego.walk.shards import shard_walkers

ROOT = workflow.basedir

validate_config(config, os.path.join(ROOT, "workflow", "schemas", "config.schema.yaml"))

check_consistency(config, ROOT)
# Every job's settings built once from the config (flying windows, time zone, walk models, ...),
# so that a bad value stops the run before the first job; in the main process only, as the
# jobs, which read this file again, would repeat it.
if workflow.is_main_process:
    from dronego.settings_check import check_settings

    check_settings(config, ROOT)
# The numbers of bases the trade-offs compare (tradeoff.k; null: 1 to bases.k_max).
TRADEOFF_K = config["tradeoff"]["k"] or list(range(1, config["bases"]["k_max"] + 1))
DATA_SOURCE = data_source(config, ROOT)

# The settings of every experiment that runs (walks.run, in its order): walks.defaults with the
# experiment's own keys. Every rule and script reads experiment settings from here.
EXPERIMENT_SETTINGS = resolve_experiments(config)
EXPERIMENTS = list(EXPERIMENT_SETTINGS)

# The campaign sources that run (campaign.source: one name or a list), planner first, and the
# walk experiment the walk source flies.
CAMPAIGN_SOURCES = campaign_sources(config)
# The campaign source the per-base briefings read (briefing.smk): the planner's when it runs.
BRIEFING_SOURCE = CAMPAIGN_SOURCES[0]
CAMPAIGN_WALKS = config["campaign"]["walk_experiment"]


wildcard_constraints:
    experiment="|".join(re.escape(e) for e in EXPERIMENTS),
    base=r"\d+",
    shard=r"\d+",
    source="planner|walk",
    layer="land|contours",
    mix=r"\d+",
    k=r"\d+",


def project_path(path):
    """A config path, resolved relative to the project root unless absolute (or a URL)."""
    if path is None or path.startswith(("http://", "https://")) or os.path.isabs(path):
        return path
    return os.path.join(ROOT, path)


MIRROR = project_path(config["data"]["mirror"])


def user_files():
    """data.files with its paths (and the elevation's paths or globs) resolved like every
    config path; data.files.roads_attribute as it is."""
    files = dict(config["data"]["files"])
    for key in ("roads", "land", "contours"):
        files[key] = project_path(files[key])
    elevation = files["elevation"]
    if elevation is not None:
        items = [elevation] if isinstance(elevation, str) else elevation
        files["elevation"] = [project_path(item) for item in items]
    return files


def no_fly_input(wildcards=None):
    """The no-fly zones' polygon file (config field.no_fly, resolved like every config path)
    as a list: [] when none is set."""
    path = config["field"]["no_fly"]
    return [] if path is None else [project_path(path)]


def dataset_available(role):
    """Whether an optional dataset (land outline, contours) is configured for this source."""
    if DATA_SOURCE == "mirror":
        return len(manifest_entries(MIRROR, role)) > 0
    if DATA_SOURCE == "files":
        return config["data"]["files"][role] is not None
    return config["data"]["download"][role] is not None


def optional_layers():
    """The optional layers (land, contours) this source provides."""
    return [layer for layer in ("land", "contours") if dataset_available(layer)]


def field_inputs(wildcards):
    """Inputs of build_field: the datasets this source provides."""
    inputs = {
        "elevation": rules.retrieve_elevation.output[0],
        "roads": rules.retrieve_roads.output[0],
        "destinations": project_path(config["destinations"]),
    }
    for layer in optional_layers():
        inputs[layer] = expand(rules.retrieve_layer.output[0], layer=layer)[0]
    if no_fly_input():
        inputs["no_fly"] = no_fly_input()[0]
    return inputs


def fleet_inputs(wildcards):
    """The four fleet tables of the config, as named inputs (drones, bays, packages, container)."""
    return {
        name: project_path(config["fleet"][name])
        for name in ("drones", "bays", "packages", "container")
    }


# The walk keys shared by every experiment that a walk reads: the max flight distance, the
# distance in gamma and the stall limit.
SHARED_WALK_SETTINGS = {
    key: config["walks"][key] for key in ("mfd_km", "gamma_distance", "max_proposals")
}


def walk_settings(experiment):
    """What a walk of ``experiment`` depends on: its model, alpha, beta, K and decay (its batch
    and shard sizes only decide which walkers a job walks)."""
    settings = EXPERIMENT_SETTINGS[experiment]
    return {key: settings[key] for key in ("model", "alpha", "beta", "K", "decay")}


def shard_count(experiment):
    """Shards of one experiment per base: walkers_per_base split into walkers_per_shard."""
    settings = EXPERIMENT_SETTINGS[experiment]
    return -(-settings["walkers_per_base"] // settings["walkers_per_shard"])


def shard_mem_mb(wildcards):
    """Memory (MB) a walk shard job asks for, which grows with its walkers: 800 MB and 1 MB per
    200 walkers. Measured (max_rss): 370 MB for a default shard of 5 000 walkers, 1 590 MB for
    one of 500 000 on the test region; this is about twice that."""
    settings = EXPERIMENT_SETTINGS[wildcards.experiment]
    walkers = min(settings["walkers_per_shard"], settings["walkers_per_base"])
    return 800 + walkers // 200


def shard_range(wildcards):
    """[first, last + 1] of the walker indices of one shard of an experiment."""
    settings = EXPERIMENT_SETTINGS[wildcards.experiment]
    walkers = shard_walkers(
        int(wildcards.shard), settings["walkers_per_base"], settings["walkers_per_shard"]
    )
    return [int(walkers[0]), int(walkers[-1]) + 1]


def base_ids():
    """The bases chosen by cluster_bases (a checkpoint: known once it has run)."""
    import pandas as pd

    table = pd.read_csv(checkpoints.cluster_bases.get().output.bases)
    return [int(b) for b in table["base"]]


def shards_of(experiment, bases):
    """The walk shards of ``experiment`` from ``bases``."""
    return [
        path
        for base in bases
        for path in expand(
            rules.simulate_walks.output.shard,
            experiment=experiment,
            base=base,
            shard=range(shard_count(experiment)),
        )
    ]


def experiment_shards(wildcards):
    """Every walk shard of an experiment, all bases."""
    return shards_of(wildcards.experiment, base_ids())


def first_batch(wildcards):
    """The walk shards of the learning experiment from one base."""
    return shards_of(config["learning"]["experiment"], [wildcards.base])


def campaign_candidates(wildcards):
    """The candidate sorties of a campaign source: the planner's pools of every base, or the
    walk shards of campaign.walk_experiment."""
    if wildcards.source == "planner":
        return expand(rules.plan_sorties.output.pool, base=base_ids())
    return shards_of(CAMPAIGN_WALKS, base_ids())


def campaign_filmed(wildcards):
    """The files of campaign.filmed (routes already flown; a folder: its .plan files), its
    paths resolved like every config path (from the project root, whatever --directory), so
    that a change re-plans the campaign; [] when it is null."""
    filmed = config["campaign"]["filmed"]
    if filmed is not None:
        filmed = [project_path(p) for p in ([filmed] if isinstance(filmed, str) else filmed)]
    return [str(p) for p in filmed_paths(filmed)]


def briefing_campaign(name):
    """The output ``name`` of plan_campaign for the briefings' source (rule write_briefing)."""
    return expand(getattr(rules.plan_campaign.output, name), source=BRIEFING_SOURCE)[0]


def briefing_targets(wildcards):
    """The flight briefings of every base (PDF and zip; rule write_briefing)."""
    return expand(
        [rules.write_briefing.output.pdf, rules.write_briefing.output.bundle], base=base_ids()
    )


def per_experiment(name):
    """The report input ``name`` of REPORT_PER_EXPERIMENT (report.smk): that rule output of
    every experiment that runs, in walks.run order."""
    return expand(REPORT_PER_EXPERIMENT[name], experiment=EXPERIMENTS)


def report_data(wildcards):
    """The raw-input folders whose provenance.json the report lists."""
    folders = [rules.retrieve_elevation.output[0], rules.retrieve_roads.output[0]]
    return folders + expand(rules.retrieve_layer.output[0], layer=optional_layers())


def report_manifest(wildcards):
    """The mirror's MANIFEST.csv when the data come from the mirror."""
    return [os.path.join(MIRROR, "MANIFEST.csv")] if DATA_SOURCE == "mirror" else []


# The trade-offs (tradeoffs.smk, docs/model.md section 14).
def tradeoff_keys(*keys):
    """The ``tradeoff`` keys a rule reads."""
    return {key: config["tradeoff"][key] for key in keys}


def planner_keys(*keys):
    """The ``planner`` keys a rule reads."""
    return {key: config["planner"][key] for key in keys}


def sortie_campaign(time_limit_s, iteration_limit):
    """The ``campaign`` keys a pool of candidate sorties reads, with the solver's limits
    (the campaign's, or the sweep's tradeoff.time_limit_s and iteration_limit)."""
    keys = ("hours", "turnaround_min", "method", "start", "timezone", "windows")
    return {
        **{key: config["campaign"][key] for key in keys},
        "time_limit_s": time_limit_s,
        "iteration_limit": iteration_limit,
    }


def system_inputs(wildcards):
    """The inputs of a system the trade-offs fly: the fleet tables, the field, the
    destinations, the load splits and campaign.filmed's files."""
    return {
        **fleet_inputs(wildcards),
        "field": rules.build_field.output.field,
        "destinations": project_path(config["destinations"]),
        "splits": rules.pack_cargo_bays.output.splits,
        "filmed": campaign_filmed(wildcards),
    }


# What a system the trade-offs fly reads: the reach (bases), the deliveries and the campaign.
SYSTEM_PARAMS = system_params(config)


def sweep_given_pool(wildcards):
    """The pool whose routes start a base's sweep pool: the main campaign's (plan_sorties)
    when the containers ship the paper's fill, the same system with fewer drones, so that its
    starts are not built twice; none under fleet.fill: recommended (the main pool then
    follows the recommendation, which follows the sweep)."""
    if config["fleet"]["fill"] != "paper":
        return []
    return expand(rules.plan_sorties.output.pool, base=wildcards.base)


def mix_rows(wildcards):
    """The row of every container mix (list_container_mixes, a checkpoint)."""
    import pandas as pd

    mixes = pd.read_csv(checkpoints.list_container_mixes.get().output.mixes)
    return [
        expand(rules.evaluate_container_mix.output.row, base=int(b), mix=int(m))[0]
        for b, m in zip(mixes["base"], mixes["mix"])
    ]


def bases_k_pools(wildcards):
    """The pools evaluate_bases flies for ``wildcards.k``: the main campaign's when k is the
    number of bases chosen and the containers ship the paper's fill (the same system);
    otherwise none (planned in the job)."""
    if config["fleet"]["fill"] != "paper" or int(wildcards.k) != len(base_ids()):
        return []
    return expand(rules.plan_sorties.output.pool, base=base_ids())
