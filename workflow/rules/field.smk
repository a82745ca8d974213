# The field (docs/model.md section 2): elevation, road importance and land on the equal-area grid,
# and the no-fly zones' cells when field.no_fly names a polygon file (an input then: no_fly_input).


rule build_field:
    input:
        unpack(field_inputs),
    output:
        field="results/field/field.tif",
        quicklook="results/field/field.png",
        summary="results/field/summary.json",
    log:
        "logs/build_field.log",
    benchmark:
        "benchmarks/build_field.tsv"
    resources:
        mem_mb=1200,
        runtime=5,
    params:
        name=config["run"]["name"],
        bbox=config["region"]["bbox"],
        field=config["field"],
    message:
        "Building the field on a {params.field[cell_size_m]} m grid"
    script:
        "../scripts/build_field.py"
