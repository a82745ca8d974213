# The report: the parameterised notebooks in notebooks/, executed with papermill on the results
# of this run and rendered into one self-contained HTML file (images and plotly.js inlined).
# Every named input is passed to the notebooks as the parameter of the same name (per-experiment
# inputs as {experiment: path}); each notebook takes the ones its parameters cell declares.
# The raw-input folders and the mirror's manifest come from report_data and report_manifest
# (common.smk).

REPORT_NOTEBOOKS = ["01_field_and_fleet", "02_routes", "03_analyses"]


rule render_report:
    input:
        notebooks=[project_path(f"notebooks/{name}.ipynb") for name in REPORT_NOTEBOOKS],
        drones_csv=project_path(config["fleet"]["drones"]),
        field_png=rules.build_field.output.quicklook,
        field_summary=rules.build_field.output.summary,
        field_tif=rules.build_field.output.field,
        ranges_csv=rules.compute_ranges.output.ranges,
        drone_plans_csv=rules.pack_cargo_bays.output.plans,
        bay_packings_png=rules.pack_cargo_bays.output.figure,
        bases_png="results/bases/bases.png",
        bases_csv="results/bases/bases.csv",
        bases_gpkg="results/bases/bases.gpkg",
        base_destinations_csv="results/bases/base_destinations.csv",
        bases_by_k_csv="results/bases/bases_by_k.csv",
        fleet_csv=rules.select_fleet.output.fleet,
        transfers_csv=rules.select_fleet.output.transfers,
        containers_csv=rules.pack_containers.output.summary,
        items_csv=rules.pack_containers.output.packed_items,
        containers_png=rules.pack_containers.output.figure,
        routes_png=expand(rules.export_best_routes.output.figure, experiment=EXPERIMENTS),
        walk_summary_csv=expand(rules.collect_walks.output.summary, experiment=EXPERIMENTS),
        pairs_csv=expand(rules.combine_routes.output.pairs, experiment=EXPERIMENTS),
        fleet_routes_csv=expand(rules.combine_routes.output.fleet_routes, experiment=EXPERIMENTS),
        island_csv=expand(rules.combine_routes.output.island, experiment=EXPERIMENTS),
        chosen_routes_geojson=expand(rules.combine_routes.output.geojson, experiment=EXPERIMENTS),
        sensitivity_png=rules.fit_sensitivity.output.figure,
        regression_csv=rules.fit_sensitivity.output.regression,
        lognormal_csv=rules.fit_sensitivity.output.lognormal,
        neighbours_csv=rules.fit_sensitivity.output.neighbours,
        learning_csv=rules.compare_learning.output.comparison,
        learning_png=rules.compare_learning.output.figure,
        data=report_data,
        manifest_csv=report_manifest,
    output:
        html="results/report/report.html",
        config="results/report/config.yaml",
        notebooks=expand("results/report/{name}.ipynb", name=REPORT_NOTEBOOKS),
    log:
        "logs/render_report.log",
    params:
        run_name=config["run"]["name"],
        experiments=EXPERIMENTS,
        kernel_name="python3",
    message:
        "Rendering the report of {params.run_name} into {output.html}"
    script:
        "../scripts/render_report.py"
