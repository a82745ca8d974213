# DroneGo: drone disaster-response design workflow (Puerto Rico 2017 scenario).
# Thin entry point: configuration, validation, rule modules and the default target. The modules
# are included in the order of the stages, so that each rule names its inputs by reference to
# the rules before it (rules.<rule>.output.<name>). Every rule but the local retrieve rules
# declares resources (mem_mb; runtime in minutes), sized from the benchmarks/ of a default run
# with at least 2x headroom (a walk shard's memory grows with its walkers), and writes a
# benchmark file there; on a cluster each job asks for them (profiles/slurm).
from snakemake.utils import min_version

min_version("9.0")

# Every figure is written to a file: jobs use the non-interactive matplotlib backend.
os.environ.setdefault("MPLBACKEND", "Agg")


configfile: os.path.join(workflow.basedir, "config", "config.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/data.smk"
include: "workflow/rules/field.smk"
include: "workflow/rules/fleet.smk"
include: "workflow/rules/bases.smk"
include: "workflow/rules/walks.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/planner.smk"
include: "workflow/rules/delivery.smk"
include: "workflow/rules/campaign.smk"
include: "workflow/rules/tradeoffs.smk"
include: "workflow/rules/briefing.smk"
include: "workflow/rules/learning.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        rules.build_field.output,
        rules.pack_cargo_bays.output,
        rules.cluster_bases.output,
        rules.select_fleet.output,
        rules.pack_containers.output,
        rules.plan_deliveries.output,
        rules.plot_timelines.output,
        expand(rules.collect_walks.output, experiment=EXPERIMENTS),
        expand(rules.export_best_routes.output, experiment=EXPERIMENTS),
        expand(rules.combine_routes.output, experiment=EXPERIMENTS),
        rules.fit_sensitivity.output,
        expand(rules.export_missions.output, experiment=EXPERIMENTS),
        rules.summarise_plans.output,
        rules.export_planned_routes.output,
        rules.export_planned_missions.output,
        expand(rules.plan_campaign.output, source=CAMPAIGN_SOURCES),
        rules.summarise_campaigns.output,
        rules.summarise_tradeoffs.output,
        rules.plot_tradeoffs.output,
        rules.write_memo.output,
        briefing_targets,
        rules.render_report.output,
        rules.compare_learning.output,
