# The reconnaissance campaign over time (docs/model.md section 10): every reconnaissance drone
# flies sorties back to back, each taking the candidate sortie of its base that films the most
# road importance not filmed yet, in the time its medical deliveries leave when it flies both
# (section 13; it is flown again without them, for the comparison). The candidates of source
# "planner" are planned per base (plan_sorties); those of source "walk" are the walks of
# campaign.walk_experiment.


rule plan_sorties:
    input:
        unpack(fleet_inputs),
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
        fleet=rules.select_fleet.output.fleet,
        distances=rules.compute_distances.output.distances,
        filmed=campaign_filmed,
    output:
        pool="results/campaign/planner/pool/{base}.parquet",
    log:
        "logs/plan_sorties/{base}.log",
    benchmark:
        "benchmarks/plan_sorties/{base}.tsv"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=lambda wildcards, attempt: 10 * attempt,
    params:
        mfd_km=config["walks"]["mfd_km"],
        planner={
            key: config["planner"][key] for key in ("routes", "reserve_share", "exact_radius_m")
        },
        campaign={
            key: config["campaign"][key]
            for key in (
                "hours",
                "turnaround_min",
                "method",
                "time_limit_s",
                "iteration_limit",
                "start",
                "timezone",
                "windows",
            )
        },
        # the speed cap only: the flight plans' other keys do not change the pool
        missions={"max_speed_ms": config["missions"]["max_speed_ms"]},
        bbox=config["region"]["bbox"],
        seed=config["seed"],
    message:
        "Planning the candidate campaign sorties of base {wildcards.base}"
    script:
        "../scripts/plan_sorties.py"


rule plan_campaign:
    input:
        unpack(fleet_inputs),
        candidates=campaign_candidates,
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
        fleet=rules.select_fleet.output.fleet,
        filmed=campaign_filmed,
        no_fly=no_fly_input,
        deliveries=rules.plan_deliveries.output.schedule,
    output:
        schedule="results/campaign/{source}/schedule.csv",
        curve="results/campaign/{source}/curve.csv",
        curve_no_deliveries="results/campaign/{source}/curve_no_deliveries.csv",
        sorties="results/campaign/{source}/sorties.parquet",
        geojson="results/campaign/{source}/sorties.geojson",
        kml="results/campaign/{source}/sorties.kml",
        missions=directory("results/campaign/{source}/missions"),
        windows="results/campaign/{source}/windows.csv",
    log:
        "logs/plan_campaign/{source}.log",
    benchmark:
        "benchmarks/plan_campaign/{source}.tsv"
    resources:
        mem_mb=3000,
        runtime=10,
    params:
        mfd_km=config["walks"]["mfd_km"],
        planner={key: config["planner"][key] for key in ("routes", "reserve_share")},
        campaign={
            key: config["campaign"][key]
            for key in (
                "hours",
                "turnaround_min",
                "targets",
                "start",
                "timezone",
                "windows",
                "min_new_share",
            )
        },
        walk_experiment=CAMPAIGN_WALKS,
        missions=config["missions"],
        bbox=config["region"]["bbox"],
    message:
        "Scheduling the {wildcards.source} campaign of every reconnaissance drone"
    script:
        "../scripts/plan_campaign.py"


rule summarise_campaigns:
    input:
        schedules=expand(rules.plan_campaign.output.schedule, source=CAMPAIGN_SOURCES),
        curves=expand(rules.plan_campaign.output.curve, source=CAMPAIGN_SOURCES),
        curves_no_deliveries=expand(
            rules.plan_campaign.output.curve_no_deliveries, source=CAMPAIGN_SOURCES
        ),
        windows=expand(rules.plan_campaign.output.windows, source=CAMPAIGN_SOURCES),
    output:
        summary="results/campaign/summary.csv",
        figure="results/campaign/coverage_curve.png",
    log:
        "logs/summarise_campaigns.log",
    benchmark:
        "benchmarks/summarise_campaigns.tsv"
    resources:
        mem_mb=800,
        runtime=5,
    params:
        sources=CAMPAIGN_SOURCES,
        name=config["run"]["name"],
        hours=config["campaign"]["hours"],
        targets=config["campaign"]["targets"],
        start=config["campaign"]["start"],
        timezone=config["campaign"]["timezone"],
        bbox=config["region"]["bbox"],
    message:
        "Comparing the campaigns of {params.sources}: hours until the roads are filmed"
    script:
        "../scripts/summarise_campaigns.py"
