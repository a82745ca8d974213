# Default profile, picked up automatically by `snakemake` run from the project root.
cores: all
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
