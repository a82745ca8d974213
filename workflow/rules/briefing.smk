# Per-base flight briefings (issue 23): for each base a printable PDF (a map of its reach with
# the first flying day's sorties, the sortie table, the container's contents, the delivery
# drone's reach) and a zip for its team with the base's QGroundControl plans of every day, its
# KML and the PDF. They read the first campaign source's outputs (the planner's when it runs).
# Each PDF also gets the base's delivery timetable page (results/delivery/schedule.csv and
# summary.csv: every delivery sortie, surge multiple, stock-out date, shortfalls) and its zip
# the delivery plans named in the base's rows (results/delivery/missions, under delivery/).

rule write_briefing:
    input:
        unpack(fleet_inputs),
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
        assignment=rules.cluster_bases.output.assignment,
        destinations=project_path(config["destinations"]),
        fleet=rules.select_fleet.output.fleet,
        containers=rules.pack_containers.output.summary,
        schedule=briefing_campaign("schedule"),
        windows=briefing_campaign("windows"),
        sorties=briefing_campaign("sorties"),
        kml=briefing_campaign("kml"),
        missions=briefing_campaign("missions"),
        delivery_schedule="results/delivery/schedule.csv",
        delivery_summary="results/delivery/summary.csv",
        delivery_missions="results/delivery/missions",
    output:
        pdf="results/briefings/base_{base}.pdf",
        bundle="results/briefings/base_{base}.zip",
    log:
        "logs/write_briefing/{base}.log",
    benchmark:
        "benchmarks/write_briefing/{base}.tsv"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=5,
    params:
        source=BRIEFING_SOURCE,
        # the sortie budget, by which the map is zoomed to the base's reach
        mfd_km=config["walks"]["mfd_km"],
        reserve_share=config["planner"]["reserve_share"],
        max_speed_ms=config["missions"]["max_speed_ms"],
    message:
        "Writing the flight briefing of base {wildcards.base} ({params.source} campaign)"
    script:
        "../scripts/write_briefing.py"
