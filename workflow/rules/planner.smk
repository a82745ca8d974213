# Optimised reconnaissance planner (docs/model.md section 9): per base, the routes of its
# reconnaissance drones planned as a prize-collecting vehicle-routing problem on the walk's
# field, in the walk's route format, so every consumer treats planned and walked routes alike.


# A base's client distances, computed once at the route budget (the largest: a campaign sortie
# is never longer) and read by plan_routes and plan_sorties.
rule compute_distances:
    input:
        unpack(fleet_inputs),
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
    output:
        distances="results/plans/distances/{base}.npz",
    log:
        "logs/compute_distances/{base}.log",
    benchmark:
        "benchmarks/compute_distances/{base}.tsv"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=lambda wildcards, attempt: 10 * attempt,
    params:
        mfd_km=config["walks"]["mfd_km"],
        planner={key: config["planner"][key] for key in ("reserve_share", "exact_radius_m")},
    message:
        "Computing the client distances of base {wildcards.base}"
    script:
        "../scripts/compute_distances.py"


rule plan_routes:
    input:
        unpack(fleet_inputs),
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
        fleet=rules.select_fleet.output.fleet,
        distances=rules.compute_distances.output.distances,
    output:
        plans="results/plans/{base}.parquet",
        progress="results/plans/{base}_progress.csv",
    log:
        "logs/plan_routes/{base}.log",
    benchmark:
        "benchmarks/plan_routes/{base}.tsv"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=lambda wildcards, attempt: 10 * attempt,
    params:
        mfd_km=config["walks"]["mfd_km"],
        planner={
            key: config["planner"][key]
            for key in (
                "routes",
                "reserve_share",
                "time_limit_s",
                "iteration_limit",
                "exact_radius_m",
                "progress_s",
            )
        },
        seed=config["seed"],
    message:
        "Planning the reconnaissance routes of base {wildcards.base}"
    script:
        "../scripts/plan_routes.py"


rule summarise_plans:
    input:
        unpack(fleet_inputs),
        plans=lambda wildcards: expand(rules.plan_routes.output.plans, base=base_ids()),
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
        walk_summary=expand(
            rules.collect_walks.output.summary, experiment=config["planner"]["compare_experiment"]
        )[0],
        walk_fleet_routes=expand(
            rules.combine_routes.output.fleet_routes,
            experiment=config["planner"]["compare_experiment"],
        )[0],
    output:
        summary="results/plans/summary.csv",
        fleet_routes="results/plans/fleet_routes.csv",
    log:
        "logs/summarise_plans.log",
    benchmark:
        "benchmarks/summarise_plans.tsv"
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        mfd_km=config["walks"]["mfd_km"],
        experiment=config["planner"]["compare_experiment"],
    message:
        "Comparing the planned routes with the walk's"
    script:
        "../scripts/summarise_plans.py"


# Consumers of the planned routes: the route export with its figures, and the flight plans. The
# planned routes have the walk shards' columns (outcome "planned"), so the walk's export
# functions and the export_missions script serve them unchanged. The planner is compared with
# the walk experiment planner.compare_experiment (its best feasible route, its greedy fleet set).
PLANNER_COMPARE = config["planner"]["compare_experiment"]


rule export_planned_routes:
    input:
        unpack(fleet_inputs),
        plans=lambda wildcards: expand(rules.plan_routes.output.plans, base=base_ids()),
        progress=lambda wildcards: expand(rules.plan_routes.output.progress, base=base_ids()),
        summary=rules.summarise_plans.output.summary,
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
        walk_routes=expand(rules.export_best_routes.output.geojson, experiment=PLANNER_COMPARE)[0],
        walk_chosen=expand(rules.combine_routes.output.geojson, experiment=PLANNER_COMPARE)[0],
        walks=expand(rules.collect_walks.output.walks, experiment=PLANNER_COMPARE)[0],
    output:
        geojson="results/routes/planner/best_routes.geojson",
        figure="results/routes/planner/routes_by_base.png",
        progress="results/routes/planner/progress.png",
    log:
        "logs/export_planned_routes.log",
    benchmark:
        "benchmarks/export_planned_routes.tsv"
    resources:
        mem_mb=1200,
        runtime=5,
    params:
        name=config["run"]["name"],
        experiment=PLANNER_COMPARE,
    message:
        "Exporting the planned routes, zoomed per base beside walk experiment {params.experiment}"
    script:
        "../scripts/export_planned_routes.py"


# The walk's export_missions on the planner's fleet routes (results/plans/fleet_routes.csv has
# the columns of a combine fleet_routes.csv); params.experiment names them "planner".
use rule export_missions as export_planned_missions with:
    input:
        unpack(fleet_inputs),
        shards=lambda wildcards: expand(rules.plan_routes.output.plans, base=base_ids()),
        fleet_routes=rules.summarise_plans.output.fleet_routes,
        field=rules.build_field.output.field,
        no_fly=no_fly_input,
    output:
        directory("results/missions/planner"),
    log:
        "logs/export_planned_missions.log",
    benchmark:
        "benchmarks/export_planned_missions.tsv"
    params:
        experiment="planner",
    message:
        "Writing flight plans (GeoJSON, KML, QGroundControl) of the planner's fleet routes"
