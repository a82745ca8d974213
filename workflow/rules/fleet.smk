# Fleet (MODEL.md sections 3-5): flight ranges, cargo-bay plans, drones per base and the
# container configuration of each base.


rule compute_ranges:
    input:
        unpack(fleet_inputs),
        destinations=project_path(config["destinations"]),
    output:
        ranges="results/fleet/ranges.csv",
    log:
        "logs/compute_ranges.log",
    params:
        mdc_factor=config["fleet"]["mdc_factor"],
    message:
        "Computing flight ranges under load (k = {params.mdc_factor})"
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
        figure="results/fleet/bay_packings.png",
    log:
        "logs/pack_cargo_bays.log",
    message:
        "Deciding every cargo-bay plan exactly"
    script:
        "../scripts/pack_cargo_bays.py"


rule select_fleet:
    input:
        unpack(fleet_inputs),
        plans=rules.pack_cargo_bays.output.plans,
        placements=rules.pack_cargo_bays.output.placements,
        bases="results/bases/bases.csv",
        assignment="results/bases/base_destinations.csv",
    output:
        fleet="results/fleet/fleet.csv",
        transfers="results/fleet/transfers.csv",
        figure="results/fleet/delivery_packings.png",
    log:
        "logs/select_fleet.log",
    params:
        mdc_factor=config["fleet"]["mdc_factor"],
        range_model=config["fleet"]["range_model"],
        tight_margin_km=config["fleet"]["tight_margin_km"],
        spares_factor=config["fleet"]["spares_factor"],
        tethered_per_base=config["fleet"]["tethered_per_base"],
    message:
        "Selecting the drones of each base"
    script:
        "../scripts/select_fleet.py"


rule pack_containers:
    input:
        unpack(fleet_inputs),
        destinations=project_path(config["destinations"]),
        fleet=rules.select_fleet.output.fleet,
        assignment="results/bases/base_destinations.csv",
    output:
        summary="results/containers/containers.csv",
        packed_items="results/containers/items.csv",
        figure="results/containers/containers.png",
    log:
        "logs/pack_containers.log",
    message:
        "Packing one container per base"
    script:
        "../scripts/pack_containers.py"
