# Walks (docs/model.md section 6): the biased random walk from every base, in shards of walkers.
# Wildcards carry data identity: the experiment (one of walks.run, its settings resolved from
# walks.defaults and walks.experiments in common.smk), the base and the shard; every setting is
# read from config. A shard job gets only what its walks depend on: the experiment's walk
# settings, the shared walk keys, the seed and its walker indices.


rule simulate_walks:
    input:
        unpack(fleet_inputs),
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
    output:
        shard="results/walks/{experiment}/{base}/shard_{shard}.parquet",
    log:
        "logs/simulate_walks/{experiment}/{base}/shard_{shard}.log",
    benchmark:
        "benchmarks/simulate_walks/{experiment}/{base}/shard_{shard}.tsv"
    threads: 2
    resources:
        mem_mb=shard_mem_mb,
        runtime=10,
    params:
        seed=config["seed"],
        walks=SHARED_WALK_SETTINGS,
        settings=lambda wildcards: walk_settings(wildcards.experiment),
        walkers=shard_range,
    message:
        "Walking shard {wildcards.shard} of experiment {wildcards.experiment} from base {wildcards.base}"
    script:
        "../scripts/simulate_walks.py"


rule collect_walks:
    input:
        experiment_shards,
    output:
        walks="results/walks/{experiment}/walks.parquet",
        summary="results/walks/{experiment}/summary.csv",
    log:
        "logs/collect_walks/{experiment}.log",
    benchmark:
        "benchmarks/collect_walks/{experiment}.tsv"
    resources:
        mem_mb=400,
        runtime=5,
    params:
        mfd_km=config["walks"]["mfd_km"],
    message:
        "Collecting the walks of experiment {wildcards.experiment}"
    script:
        "../scripts/collect_walks.py"


rule export_best_routes:
    input:
        shards=experiment_shards,
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
    output:
        geojson="results/routes/{experiment}/best_routes.geojson",
        figure="results/routes/{experiment}/best_routes.png",
    log:
        "logs/export_best_routes/{experiment}.log",
    benchmark:
        "benchmarks/export_best_routes/{experiment}.tsv"
    resources:
        mem_mb=1200,
        runtime=5,
    params:
        name=config["run"]["name"],
        best=config["walks"]["best_routes"],
    message:
        "Exporting the best routes of experiment {wildcards.experiment}"
    script:
        "../scripts/export_best_routes.py"
