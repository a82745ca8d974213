# The trade-offs HELP, Inc. asks to understand (docs/model.md section 14): per base, container
# mixes from the paper's fill to more reconnaissance drones (tradeoff.step_drones a step, down
# to tradeoff.min_supporting_days of stock), each flown as its own job (deliveries and the
# campaign, on one shared pool per base planned for the base's largest mix), and k = 1, 2, 3
# bases flown alike; the recommended mix (fleet.fill: recommended ships it) and the memo.


checkpoint list_container_mixes:
    input:
        unpack(fleet_inputs),
        bases=rules.cluster_bases.output.bases,
        assignment=rules.cluster_bases.output.assignment,
        splits=rules.pack_cargo_bays.output.splits,
        destinations=project_path(config["destinations"]),
    output:
        mixes="results/tradeoffs/mixes.csv",
        packed_items="results/tradeoffs/mix_items.csv",
        paper_fleet="results/tradeoffs/paper_fleet.csv",
    log:
        "logs/list_container_mixes.log",
    benchmark:
        "benchmarks/list_container_mixes.tsv"
    resources:
        mem_mb=800,
        runtime=10,
    params:
        reach=asdict(BaseSettings.from_config(config)),
        tradeoff=tradeoff_keys("min_supporting_days", "step_drones", "max_drones"),
        spares_factor=config["fleet"]["spares_factor"],
        tethered_per_base=config["fleet"]["tethered_per_base"],
    message:
        "Packing every base's container mixes (+{params.tradeoff[step_drones]} drones a step)"
    script:
        "../scripts/list_container_mixes.py"


rule plan_sweep_sorties:
    input:
        unpack(fleet_inputs),
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
        mixes=rules.list_container_mixes.output.mixes,
        distances=rules.compute_distances.output.distances,
        filmed=campaign_filmed,
        given=sweep_given_pool,
    output:
        pool="results/tradeoffs/pools/{base}.parquet",
    log:
        "logs/plan_sweep_sorties/{base}.log",
    benchmark:
        "benchmarks/plan_sweep_sorties/{base}.tsv"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=lambda wildcards, attempt: 15 * attempt,
    params:
        mfd_km=config["walks"]["mfd_km"],
        planner=planner_keys("routes", "reserve_share", "exact_radius_m"),
        campaign=sortie_campaign(
            config["tradeoff"]["time_limit_s"], config["tradeoff"]["iteration_limit"]
        ),
        missions={"max_speed_ms": config["missions"]["max_speed_ms"]},
        bbox=config["region"]["bbox"],
        seed=config["seed"],
    message:
        "Planning the sweep's candidate sorties of base {wildcards.base} (its largest mix)"
    script:
        "../scripts/plan_sweep_sorties.py"


rule evaluate_container_mix:
    input:
        unpack(system_inputs),
        mixes=rules.list_container_mixes.output.mixes,
        paper_fleet=rules.list_container_mixes.output.paper_fleet,
        bases=rules.cluster_bases.output.bases,
        assignment=rules.cluster_bases.output.assignment,
        pools=lambda wildcards: expand(rules.plan_sweep_sorties.output.pool, base=base_ids()),
    output:
        row="results/tradeoffs/mixes/{base}/{mix}.csv",
    log:
        "logs/evaluate_container_mix/{base}/{mix}.log",
    benchmark:
        "benchmarks/evaluate_container_mix/{base}/{mix}.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        **SYSTEM_PARAMS,
    message:
        "Flying container mix {wildcards.mix} of base {wildcards.base}"
    script:
        "../scripts/evaluate_container_mix.py"


rule evaluate_bases:
    input:
        unpack(system_inputs),
        plans=rules.pack_cargo_bays.output.plans,
        chosen=rules.cluster_bases.output.bases,
        pools=bases_k_pools,
    output:
        row="results/tradeoffs/bases_k/{k}.csv",
    log:
        "logs/evaluate_bases/{k}.log",
    benchmark:
        "benchmarks/evaluate_bases/{k}.tsv"
    resources:
        mem_mb=4000,
        runtime=lambda wildcards, attempt: 20 * attempt,
    params:
        **SYSTEM_PARAMS,
        seed=config["seed"],
        sortie_campaign=sortie_campaign(
            config["tradeoff"]["time_limit_s"], config["tradeoff"]["iteration_limit"]
        ),
        tethered_per_base=config["fleet"]["tethered_per_base"],
    message:
        "Placing and flying {wildcards.k} base(s) with the paper's fill"
    script:
        "../scripts/evaluate_bases.py"


rule summarise_tradeoffs:
    input:
        mixes=mix_rows,
        bases_k=expand(rules.evaluate_bases.output.row, k=TRADEOFF_K),
    output:
        container_mix="results/tradeoffs/container_mix.csv",
        recommendation="results/tradeoffs/recommendation.csv",
        bases_k="results/tradeoffs/bases_k.csv",
    log:
        "logs/summarise_tradeoffs.log",
    benchmark:
        "benchmarks/summarise_tradeoffs.tsv"
    resources:
        mem_mb=500,
        runtime=5,
    params:
        tradeoff=tradeoff_keys("min_supporting_days", "target"),
    message:
        "Recommending each base's container mix ({params.tradeoff[target]} of its reach soonest)"
    script:
        "../scripts/summarise_tradeoffs.py"


rule plot_tradeoffs:
    input:
        container_mix=rules.summarise_tradeoffs.output.container_mix,
        bases_k=rules.summarise_tradeoffs.output.bases_k,
    output:
        mix_figures=directory("results/tradeoffs/container_mix"),
        k_figure="results/tradeoffs/bases_k.png",
    log:
        "logs/plot_tradeoffs.log",
    benchmark:
        "benchmarks/plot_tradeoffs.tsv"
    resources:
        mem_mb=800,
        runtime=5,
    params:
        target=config["tradeoff"]["target"],
        floor_days=config["tradeoff"]["min_supporting_days"],
        hours=config["campaign"]["hours"],
        targets=config["campaign"]["targets"],
    message:
        "Drawing the trade-offs: hours to film against days of stock, and k bases"
    script:
        "../scripts/plot_tradeoffs.py"


rule write_memo:
    input:
        container_mix=rules.summarise_tradeoffs.output.container_mix,
        recommendation=rules.summarise_tradeoffs.output.recommendation,
        bases_k=rules.summarise_tradeoffs.output.bases_k,
        bases=rules.cluster_bases.output.bases,
        assignment=rules.cluster_bases.output.assignment,
        containers=rules.pack_containers.output.summary,
        fleet=rules.select_fleet.output.fleet,
        delivery_summary=rules.plan_deliveries.output.summary,
        delivery_schedule=rules.plan_deliveries.output.schedule,
        campaign_summary=rules.summarise_campaigns.output.summary,
        no_fly=no_fly_input,
    output:
        md="results/memo/memo.md",
        pdf="results/memo/memo.pdf",
    log:
        "logs/write_memo.log",
    benchmark:
        "benchmarks/write_memo.tsv"
    resources:
        mem_mb=800,
        runtime=5,
    params:
        name=config["run"]["name"],
        fill=config["fleet"]["fill"],
        targets=config["campaign"]["targets"],
        hours=config["campaign"]["hours"],
        start=config["campaign"]["start"],
        timezone=config["campaign"]["timezone"],
        tight_margin_km=config["fleet"]["tight_margin_km"],
        min_supporting_days=config["tradeoff"]["min_supporting_days"],
        source=BRIEFING_SOURCE,
    message:
        "Writing the memo to HELP, Inc.'s CEO"
    script:
        "../scripts/write_memo.py"
