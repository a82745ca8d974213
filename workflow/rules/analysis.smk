# Analyses (MODEL.md section 8): combining routes and sensitivity.


rule combine_routes:
    input:
        unpack(fleet_inputs),
        shards=experiment_shards,
        field=rules.build_field.output.field,
        bases="results/bases/bases.csv",
        fleet=rules.select_fleet.output.fleet,
    output:
        pairs="results/combine/{experiment}/pairs.csv",
        fleet_routes="results/combine/{experiment}/fleet_routes.csv",
        island="results/combine/{experiment}/island.csv",
        geojson="results/combine/{experiment}/chosen_routes.geojson",
    log:
        "logs/combine_routes/{experiment}.log",
    params:
        walks=config["walks"],
        analysis=config["analysis"],
    message:
        "Combining the routes of experiment {wildcards.experiment}"
    script:
        "../scripts/combine_routes.py"


rule fit_sensitivity:
    input:
        expand("results/walks/{experiment}/walks.parquet", experiment=EXPERIMENTS),
    output:
        regression="results/sensitivity/regression.csv",
        lognormal="results/sensitivity/lognormal_fits.csv",
        neighbours="results/sensitivity/neighbour_rules.csv",
        figure="results/sensitivity/sensitivity.png",
    log:
        "logs/fit_sensitivity.log",
    params:
        experiments=config["walks"]["experiments"],
        quantile=config["analysis"]["coverage_quantile"],
    message:
        "Fitting coverage regressions, lognormal laws and comparing neighbour rules"
    script:
        "../scripts/fit_sensitivity.py"


rule export_missions:
    input:
        unpack(fleet_inputs),
        shards=experiment_shards,
        fleet_routes=rules.combine_routes.output.fleet_routes,
        field=rules.build_field.output.field,
    output:
        directory("results/missions/{experiment}"),
    log:
        "logs/export_missions/{experiment}.log",
    params:
        height_m=config["missions"]["height_m"],
    message:
        "Writing flight plans (GeoJSON, KML, QGroundControl) of experiment {wildcards.experiment}"
    script:
        "../scripts/export_missions.py"
