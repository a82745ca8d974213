# Bases (docs/model.md section 5): weighted k-means over road points and destinations, bases
# snapped to road cells that reach their destinations; each base's one delivery drone type is
# chosen here and judges its reach (margins below fleet.tight_margin_km are flagged tight).
# Then the drones of each base and the container that carries them and the medicine.

from dataclasses import asdict

from dronego.fleet.base_settings import BaseSettings


checkpoint cluster_bases:
    input:
        unpack(fleet_inputs),
        field=rules.build_field.output.field,
        plans=rules.pack_cargo_bays.output.plans,
        splits=rules.pack_cargo_bays.output.splits,
        destinations=project_path(config["destinations"]),
    output:
        gpkg="results/bases/bases.gpkg",
        bases="results/bases/bases.csv",
        assignment="results/bases/base_destinations.csv",
        by_k="results/bases/bases_by_k.csv",
        figure="results/bases/bases.png",
    log:
        "logs/cluster_bases.log",
    benchmark:
        "benchmarks/cluster_bases.tsv"
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        name=config["run"]["name"],
        # A dict, not the dataclass: Snakemake compares only plain values for rerun triggers.
        settings=asdict(BaseSettings.from_config(config)),
    message:
        "Placing up to {params.settings[k_max]} bases ({params.settings[range_model]} reach)"
    script:
        "../scripts/cluster_bases.py"


rule select_fleet:
    input:
        unpack(fleet_inputs),
        splits=rules.pack_cargo_bays.output.splits,
        placements=rules.pack_cargo_bays.output.placements,
        bases=rules.cluster_bases.output.bases,
        assignment=rules.cluster_bases.output.assignment,
        # fleet.fill: recommended ships each base's recommended container mix (tradeoffs.smk)
        recommendation=lambda wildcards: (
            ["results/tradeoffs/recommendation.csv"]
            if config["fleet"]["fill"] == "recommended"
            else []
        ),
    output:
        fleet="results/fleet/fleet.csv",
        transfers="results/fleet/transfers.csv",
        figure="results/fleet/delivery_packings.png",
    log:
        "logs/select_fleet.log",
    benchmark:
        "benchmarks/select_fleet.tsv"
    resources:
        mem_mb=600,
        runtime=5,
    params:
        reach=asdict(BaseSettings.from_config(config)),
        mdc_factor=config["fleet"]["mdc_factor"],
        spares_factor=config["fleet"]["spares_factor"],
        tethered_per_base=config["fleet"]["tethered_per_base"],
        fill=config["fleet"]["fill"],
    message:
        "Selecting the drones of each base ({params.fill} fill)"
    script:
        "../scripts/select_fleet.py"


rule pack_containers:
    input:
        unpack(fleet_inputs),
        destinations=project_path(config["destinations"]),
        fleet=rules.select_fleet.output.fleet,
        assignment=rules.cluster_bases.output.assignment,
    output:
        summary="results/containers/containers.csv",
        packed_items="results/containers/items.csv",
        figure="results/containers/containers.png",
    log:
        "logs/pack_containers.log",
    benchmark:
        "benchmarks/pack_containers.tsv"
    resources:
        mem_mb=600,
        runtime=5,
    message:
        "Packing one container per base"
    script:
        "../scripts/pack_containers.py"
