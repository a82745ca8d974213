# Retrieval of raw inputs, kept apart from processing. Each dataset lands in its own folder under
# resources/data/ with a provenance.json (source, licence, sha256, retrieved at). With
# data.source = mirror the files are verified against the mirror's MANIFEST.csv before they are
# copied; with download they are fetched (Overpass via osmnx, USGS 3DEP tiles, given files);
# with files they are the user's own (data.files: an OSM extract or vector roads, GeoTIFFs).
# They are local rules: on a cluster they run on the submitting host, where the network (and
# the mirror) is, not in SLURM jobs on compute nodes that often have neither.


localrules:
    retrieve_elevation,
    retrieve_roads,
    retrieve_layer,


rule retrieve_elevation:
    output:
        directory("resources/data/elevation"),
    log:
        "logs/retrieve_elevation.log",
    params:
        source=DATA_SOURCE,
        mirror=MIRROR,
        bbox=config["region"]["bbox"],
        # auto (3DEP inside its US coverage, else Copernicus GLO-30), 3dep or copernicus.
        elevation=config["data"]["download"]["elevation"],
        # A function, so that Snakemake leaves the {tile} placeholders alone.
        urls=lambda wildcards: {
            "3dep": config["data"]["download"]["elevation_url"],
            "copernicus": config["data"]["download"]["copernicus_url"],
        },
        http=config["data"]["http"],
        dem_files=user_files()["elevation"],
        contours_given=config["data"]["files"]["contours"] is not None,
    message:
        "Retrieving elevation tiles ({params.source})"
    script:
        "../scripts/retrieve_elevation.py"


rule retrieve_roads:
    output:
        directory("resources/data/roads"),
    log:
        "logs/retrieve_roads.log",
    params:
        source=DATA_SOURCE,
        mirror=MIRROR,
        bbox=config["region"]["bbox"],
        highway_classes=config["data"]["highway_classes"],
        overpass_url=config["data"]["download"]["overpass_url"],
        overpass_timeout_s=config["data"]["download"]["overpass_timeout_s"],
        use_cache=config["data"]["download"]["use_cache"],
        cache_folder=config["data"]["download"]["cache_folder"],
        roads_file=user_files()["roads"],
        roads_attribute=config["data"]["files"]["roads_attribute"],
    message:
        "Retrieving roads ({params.source})"
    script:
        "../scripts/retrieve_roads.py"


rule retrieve_layer:
    output:
        directory("resources/data/{layer}"),
    log:
        "logs/retrieve_{layer}.log",
    params:
        source=DATA_SOURCE,
        mirror=MIRROR,
        location=lambda wildcards: project_path(config["data"]["download"][wildcards.layer]),
        http=config["data"]["http"],
        layer_file=lambda wildcards: user_files()[wildcards.layer],
    message:
        "Retrieving the {wildcards.layer} layer ({params.source})"
    script:
        "../scripts/retrieve_layer.py"
