# Analyses (docs/model.md section 8): combining routes and sensitivity.


rule combine_routes:
    input:
        unpack(fleet_inputs),
        shards=experiment_shards,
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
        fleet=rules.select_fleet.output.fleet,
    output:
        pairs="results/combine/{experiment}/pairs.csv",
        fleet_routes="results/combine/{experiment}/fleet_routes.csv",
        island="results/combine/{experiment}/island.csv",
        geojson="results/combine/{experiment}/chosen_routes.geojson",
    log:
        "logs/combine_routes/{experiment}.log",
    benchmark:
        "benchmarks/combine_routes/{experiment}.tsv"
    resources:
        mem_mb=800,
        runtime=5,
    params:
        mfd_km=config["walks"]["mfd_km"],
        top_routes=config["analysis"]["top_routes"],
        fleet_routes=config["analysis"]["fleet_routes"],
    message:
        "Combining the routes of experiment {wildcards.experiment}"
    script:
        "../scripts/combine_routes.py"


rule fit_sensitivity:
    input:
        expand(rules.collect_walks.output.walks, experiment=EXPERIMENTS),
    output:
        regression="results/sensitivity/regression.csv",
        lognormal="results/sensitivity/lognormal_fits.csv",
        neighbours="results/sensitivity/neighbour_rules.csv",
        figure="results/sensitivity/sensitivity.png",
    log:
        "logs/fit_sensitivity.log",
    benchmark:
        "benchmarks/fit_sensitivity.tsv"
    resources:
        mem_mb=900,
        runtime=5,
    params:
        # Per experiment what the analyses read: the model, its alpha and beta laws and K.
        experiments={
            name: {key: settings[key] for key in ("model", "K", "alpha", "beta")}
            for name, settings in EXPERIMENT_SETTINGS.items()
        },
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
        no_fly=no_fly_input,
    output:
        directory("results/missions/{experiment}"),
    log:
        "logs/export_missions/{experiment}.log",
    benchmark:
        "benchmarks/export_missions/{experiment}.tsv"
    resources:
        mem_mb=700,
        runtime=5,
    params:
        missions=config["missions"],
    message:
        "Writing flight plans (GeoJSON, KML, QGroundControl) of experiment {wildcards.experiment}"
    script:
        "../scripts/export_missions.py"
