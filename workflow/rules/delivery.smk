# Medical deliveries as an operation (docs/model.md section 13): each base's paths as flown to
# its destinations, every destination's day of demand split into sorties within range, the
# schedule of every day of the campaign's horizon on the delivery drones (which the campaign
# shares where the delivery drone is also the reconnaissance drone), surge capacity, stock
# and the flight plans.

from dataclasses import asdict

from dronego.fleet.base_settings import BaseSettings


rule plan_deliveries:
    input:
        unpack(fleet_inputs),
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
        assignment=rules.cluster_bases.output.assignment,
        fleet=rules.select_fleet.output.fleet,
        splits=rules.pack_cargo_bays.output.splits,
        containers=rules.pack_containers.output.summary,
        destinations=project_path(config["destinations"]),
        no_fly=no_fly_input,
    output:
        schedule="results/delivery/schedule.csv",
        summary="results/delivery/summary.csv",
        geojson="results/delivery/paths.geojson",
        kml="results/delivery/paths.kml",
        missions=directory("results/delivery/missions"),
    log:
        "logs/plan_deliveries.log",
    benchmark:
        "benchmarks/plan_deliveries.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        # A dict, not the dataclass: Snakemake compares only plain values for rerun triggers.
        reach=asdict(BaseSettings.from_config(config)),
        delivery=config["delivery"],
        campaign={
            key: config["campaign"][key]
            for key in ("hours", "turnaround_min", "start", "timezone", "windows")
        },
        missions=config["missions"],
        spares_factor=config["fleet"]["spares_factor"],
        bbox=config["region"]["bbox"],
    message:
        "Scheduling every base's medical deliveries ({params.delivery[path]} paths)"
    script:
        "../scripts/plan_deliveries.py"


# The timeline of every base's drones: one lane per flying drone, its delivery sorties and the
# campaign's reconnaissance sorties (of the briefings' source, the planner's when it runs) in
# two styles, the nights (outside the campaign's windows) shaded, zoomed to campaign.hours.
# Paths, not rules.plan_campaign: campaign.smk is included after this file.
rule plot_timelines:
    input:
        deliveries=rules.plan_deliveries.output.schedule,
        reconnaissance=f"results/campaign/{BRIEFING_SOURCE}/schedule.csv",
        windows=f"results/campaign/{BRIEFING_SOURCE}/windows.csv",
        bases=rules.cluster_bases.output.bases,
    output:
        directory("results/delivery/timelines"),
    log:
        "logs/plot_timelines.log",
    benchmark:
        "benchmarks/plot_timelines.tsv"
    resources:
        mem_mb=800,
        runtime=5,
    params:
        hours=config["campaign"]["hours"],
        start=config["campaign"]["start"],
        timezone=config["campaign"]["timezone"],
        bbox=config["region"]["bbox"],
    message:
        "Drawing the timeline of every base's drones: deliveries and reconnaissance"
    script:
        "../scripts/plot_timelines.py"
