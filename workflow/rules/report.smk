# The report: the parameterised notebooks in notebooks/, executed with papermill on the results
# of this run and rendered into one self-contained HTML file (images and plotly.js inlined).
# Every named input is passed to the notebooks as the parameter of the same name; each notebook
# takes the ones its parameters cell declares; the per-experiment inputs (REPORT_PER_EXPERIMENT)
# as {experiment: path}. The raw-input folders and the mirror's manifest come from report_data
# and report_manifest (common.smk). The planner's inputs (planner.smk) are those of notebook
# 04_planner, section "Planner vs walk", and the planner's routes of the interactive map; the
# campaign's (campaign.smk) those of 05_campaign, section "Campaign", and the campaigns'
# sorties of the map, per source (REPORT_PER_SOURCE, as {source: path}); every export's
# flight plans (missions folders) those of 05_campaign, section "Flight plans". The Answer part
# (the first cells of 01_field_and_fleet) reads the bases, containers and fleet, the field's summary, the campaign's
# summary and its first source's (the planner's) schedule, windows, missions, KML and GeoJSON,
# and the deliveries' schedule, summary and timelines (results/delivery, section "Deliveries"),
# and the trade-offs' recommendation beside the paper's fill (results/tradeoffs, section "Bases
# and containers"); it names the briefings (results/briefings, another rule's) without depending
# on them. The trade-offs' tables and figures (results/tradeoffs, tradeoffs.smk; named by path,
# like the deliveries') are those of 05_campaign, section "Trade-offs".

REPORT_NOTEBOOKS = ["01_field_and_fleet", "02_routes", "03_analyses", "04_planner", "05_campaign"]

# The report's per-experiment inputs, defined once: notebook parameter -> the rule output it
# collects for every experiment that runs. render_report takes each as the named input of the
# same name (per_experiment, common.smk) and hands the names to its script
# (params.per_experiment).
REPORT_PER_EXPERIMENT = {
    "routes_png": rules.export_best_routes.output.figure,
    "walk_summary_csv": rules.collect_walks.output.summary,
    "pairs_csv": rules.combine_routes.output.pairs,
    "fleet_routes_csv": rules.combine_routes.output.fleet_routes,
    "island_csv": rules.combine_routes.output.island,
    "chosen_routes_geojson": rules.combine_routes.output.geojson,
    "missions_dir": rules.export_missions.output[0],
}

# The report's per-source inputs: notebook parameter -> the plan_campaign output it collects for
# every campaign source that runs (campaign.source).
REPORT_PER_SOURCE = {
    "campaign_schedule_csv": rules.plan_campaign.output.schedule,
    "campaign_sorties_geojson": rules.plan_campaign.output.geojson,
    "campaign_sorties_kml": rules.plan_campaign.output.kml,
    "campaign_windows_csv": rules.plan_campaign.output.windows,
    "campaign_missions_dir": rules.plan_campaign.output.missions,
}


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
        bases_png=rules.cluster_bases.output.figure,
        bases_csv=rules.cluster_bases.output.bases,
        bases_gpkg=rules.cluster_bases.output.gpkg,
        base_destinations_csv=rules.cluster_bases.output.assignment,
        bases_by_k_csv=rules.cluster_bases.output.by_k,
        fleet_csv=rules.select_fleet.output.fleet,
        transfers_csv=rules.select_fleet.output.transfers,
        containers_csv=rules.pack_containers.output.summary,
        items_csv=rules.pack_containers.output.packed_items,
        containers_png=rules.pack_containers.output.figure,
        routes_png=per_experiment("routes_png"),
        missions_dir=per_experiment("missions_dir"),
        walk_summary_csv=per_experiment("walk_summary_csv"),
        pairs_csv=per_experiment("pairs_csv"),
        fleet_routes_csv=per_experiment("fleet_routes_csv"),
        island_csv=per_experiment("island_csv"),
        chosen_routes_geojson=per_experiment("chosen_routes_geojson"),
        sensitivity_png=rules.fit_sensitivity.output.figure,
        regression_csv=rules.fit_sensitivity.output.regression,
        lognormal_csv=rules.fit_sensitivity.output.lognormal,
        neighbours_csv=rules.fit_sensitivity.output.neighbours,
        learning_csv=rules.compare_learning.output.comparison,
        learning_png=rules.compare_learning.output.figure,
        planner_summary_csv=rules.summarise_plans.output.summary,
        planner_progress_csv=lambda wildcards: expand(
            rules.plan_routes.output.progress, base=base_ids()
        ),
        planner_routes_png=rules.export_planned_routes.output.figure,
        planner_progress_png=rules.export_planned_routes.output.progress,
        planned_routes_geojson=rules.export_planned_routes.output.geojson,
        delivery_schedule_csv="results/delivery/schedule.csv",
        delivery_summary_csv="results/delivery/summary.csv",
        delivery_timelines_dir="results/delivery/timelines",
        container_mix_csv="results/tradeoffs/container_mix.csv",
        recommendation_csv="results/tradeoffs/recommendation.csv",
        bases_k_csv="results/tradeoffs/bases_k.csv",
        tradeoff_figures_dir="results/tradeoffs/container_mix",
        bases_k_png="results/tradeoffs/bases_k.png",
        campaign_summary_csv=rules.summarise_campaigns.output.summary,
        campaign_curve_png=rules.summarise_campaigns.output.figure,
        campaign_schedule_csv=expand(
            REPORT_PER_SOURCE["campaign_schedule_csv"], source=CAMPAIGN_SOURCES
        ),
        campaign_sorties_geojson=expand(
            REPORT_PER_SOURCE["campaign_sorties_geojson"], source=CAMPAIGN_SOURCES
        ),
        campaign_sorties_kml=expand(
            REPORT_PER_SOURCE["campaign_sorties_kml"], source=CAMPAIGN_SOURCES
        ),
        campaign_windows_csv=expand(
            REPORT_PER_SOURCE["campaign_windows_csv"], source=CAMPAIGN_SOURCES
        ),
        campaign_missions_dir=expand(
            REPORT_PER_SOURCE["campaign_missions_dir"], source=CAMPAIGN_SOURCES
        ),
        planner_missions_dir=rules.export_planned_missions.output[0],
        data=report_data,
        manifest_csv=report_manifest,
    output:
        html="results/report/report.html",
        config="results/report/config.yaml",
        notebooks=expand("results/report/{name}.ipynb", name=REPORT_NOTEBOOKS),
    log:
        "logs/render_report.log",
    benchmark:
        "benchmarks/render_report.tsv"
    resources:
        mem_mb=1600,
        runtime=10,
    params:
        run_name=config["run"]["name"],
        experiments=EXPERIMENTS,
        per_experiment=list(REPORT_PER_EXPERIMENT),
        sources=CAMPAIGN_SOURCES,
        per_source=list(REPORT_PER_SOURCE),
        kernel_name="python3",
        # Read by the notebooks from the run's config (config_file); params here so that a
        # change reruns the report.
        fill=config["fleet"]["fill"],
        min_supporting_days=config["tradeoff"]["min_supporting_days"],
    message:
        "Rendering the report of {params.run_name} into {output.html}"
    script:
        "../scripts/render_report.py"
