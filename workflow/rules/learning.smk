# Experience learning (MODEL.md section 7): a recurrent network learns the moves of the best
# routes of a first batch (the walks of config learning.experiment) and proposes the moves of
# a second batch, compared on the same seeds with the same batch without learning.


rule learn_experience:
    input:
        unpack(fleet_inputs),
        shards=first_batch,
        field=rules.build_field.output.field,
        bases="results/bases/bases.csv",
    output:
        network="results/learning/{base}/network.npz",
        control="results/learning/{base}/control_network.npz",
        training="results/learning/{base}/training.csv",
        walks="results/learning/{base}/second_batch.parquet",
    log:
        "logs/learn_experience/{base}.log",
    threads: 2
    params:
        seed=config["seed"],
        walks=config["walks"],
        learning=config["learning"],
        experiment=config["walks"]["experiments"][config["learning"]["experiment"]],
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
    params:
        name=config["run"]["name"],
        seed=config["seed"],
    message:
        "Comparing the second batches with and without experience learning"
    script:
        "../scripts/compare_learning.py"
