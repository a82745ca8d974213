# Walks (MODEL.md section 6): the biased random walk from every base, in shards of walkers.
# Wildcards carry data identity: the experiment (a named set of walk settings in config), the
# base and the shard; every setting is read from config.


wildcard_constraints:
    experiment="|".join(EXPERIMENTS),
    base=r"\d+",
    shard=r"\d+",


rule simulate_walks:
    input:
        unpack(fleet_inputs),
        field=rules.build_field.output.field,
        bases="results/bases/bases.csv",
    output:
        "results/walks/{experiment}/{base}/shard_{shard}.parquet",
    log:
        "logs/simulate_walks/{experiment}/{base}/shard_{shard}.log",
    benchmark:
        "benchmarks/simulate_walks/{experiment}/{base}/shard_{shard}.tsv"
    threads: 2
    params:
        seed=config["seed"],
        walks=config["walks"],
        experiment=lambda wildcards: config["walks"]["experiments"][wildcards.experiment],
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
    message:
        "Collecting the walks of experiment {wildcards.experiment}"
    script:
        "../scripts/collect_walks.py"


rule export_best_routes:
    input:
        shards=experiment_shards,
        field=rules.build_field.output.field,
        bases="results/bases/bases.csv",
    output:
        geojson="results/routes/{experiment}/best_routes.geojson",
        figure="results/routes/{experiment}/best_routes.png",
    log:
        "logs/export_best_routes/{experiment}.log",
    params:
        name=config["run"]["name"],
        best=config["walks"]["best_routes"],
    message:
        "Exporting the best routes of experiment {wildcards.experiment}"
    script:
        "../scripts/export_best_routes.py"
