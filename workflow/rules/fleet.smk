# Fleet (docs/model.md sections 3-4): flight ranges under load and the cargo-bay plan of every
# (destination, drone). The drones of each base and its container follow the bases (bases.smk).


rule compute_ranges:
    input:
        unpack(fleet_inputs),
        destinations=project_path(config["destinations"]),
    output:
        ranges="results/fleet/ranges.csv",
    log:
        "logs/compute_ranges.log",
    benchmark:
        "benchmarks/compute_ranges.tsv"
    resources:
        mem_mb=500,
        runtime=5,
    params:
        mdc_factor=config["fleet"]["mdc_factor"],
        range_speed=config["fleet"]["range_speed"],
        max_speed_ms=config["missions"]["max_speed_ms"],
    message:
        "Computing flight ranges under load (k = {params.mdc_factor}, {params.range_speed} speed)"
    script:
        "../scripts/compute_ranges.py"


rule pack_cargo_bays:
    input:
        unpack(fleet_inputs),
        destinations=project_path(config["destinations"]),
        ranges=rules.compute_ranges.output.ranges,
    output:
        plans="results/fleet/drone_plans.csv",
        placements="results/fleet/bay_placements.json",
        splits="results/fleet/load_splits.csv",
        figure="results/fleet/bay_packings.png",
    log:
        "logs/pack_cargo_bays.log",
    benchmark:
        "benchmarks/pack_cargo_bays.tsv"
    resources:
        mem_mb=500,
        runtime=5,
    message:
        "Deciding every cargo-bay plan exactly"
    script:
        "../scripts/pack_cargo_bays.py"
