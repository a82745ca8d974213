# Bases (MODEL.md section 5): weighted k-means over road points and destinations, bases snapped
# to road cells that reach their destinations; each base's one delivery drone type is chosen
# here and judges its reach (margins below fleet.tight_margin_km are flagged tight).


checkpoint cluster_bases:
    input:
        field=rules.build_field.output.field,
        plans=rules.pack_cargo_bays.output.plans,
        destinations=project_path(config["destinations"]),
    output:
        gpkg="results/bases/bases.gpkg",
        bases="results/bases/bases.csv",
        assignment="results/bases/base_destinations.csv",
        by_k="results/bases/bases_by_k.csv",
        figure="results/bases/bases.png",
    log:
        "logs/cluster_bases.log",
    params:
        name=config["run"]["name"],
        seed=config["seed"],
        range_model=config["fleet"]["range_model"],
        tight_margin_km=config["fleet"]["tight_margin_km"],
        bases=config["bases"],
    message:
        "Placing up to {params.bases[k_max]} bases ({params.range_model} reach)"
    script:
        "../scripts/cluster_bases.py"
