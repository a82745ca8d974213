# Experience learning (docs/model.md section 7): a recurrent network learns the moves of the best
# routes of a first batch (the walks of config learning.experiment, one of walks.run) and
# proposes the moves of a second batch, compared on the same seeds with the same batch without
# learning.


rule learn_experience:
    input:
        unpack(fleet_inputs),
        shards=first_batch,
        field=rules.build_field.output.field,
        bases=rules.cluster_bases.output.bases,
    output:
        network="results/learning/{base}/network.npz",
        control="results/learning/{base}/control_network.npz",
        training="results/learning/{base}/training.csv",
        walks="results/learning/{base}/second_batch.parquet",
    log:
        "logs/learn_experience/{base}.log",
    benchmark:
        "benchmarks/learn_experience/{base}.tsv"
    threads: 2
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        seed=config["seed"],
        walks=SHARED_WALK_SETTINGS,
        settings=walk_settings(config["learning"]["experiment"]),
        learning=config["learning"],
    message:
        "Learning from the best routes of base {wildcards.base} and walking a second batch"
    script:
        "../scripts/learn_experience.py"


rule compare_learning:
    input:
        walks=lambda wildcards: expand(rules.learn_experience.output.walks, base=base_ids()),
        training=lambda wildcards: expand(rules.learn_experience.output.training, base=base_ids()),
    output:
        comparison="results/learning/comparison.csv",
        figure="results/learning/learning.png",
    log:
        "logs/compare_learning.log",
    benchmark:
        "benchmarks/compare_learning.tsv"
    resources:
        mem_mb=900,
        runtime=5,
    params:
        name=config["run"]["name"],
        seed=config["seed"],
    message:
        "Comparing the second batches with and without experience learning"
    script:
        "../scripts/compare_learning.py"
