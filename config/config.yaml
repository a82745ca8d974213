# DroneGo configuration: the Puerto Rico 2017 scenario (defaults equal docs/model.md).
# Every key is documented once, in workflow/schemas/config.schema.yaml (meaning, unit, allowed
# values), which validates the merged configuration at start; config/README.md explains how
# override files (--configfile) and the walk experiments compose. Relative paths are relative
# to the project root.

# The scenario's label in figures and the report.
run:
  name: Puerto Rico

# The one random seed.
seed: 2019

# Area of interest [west, south, east, north] in degrees.
region:
  bbox: [-67.40, 17.85, -65.50, 18.60]

# Delivery locations and daily demand (docs/model.md section 1).
destinations: config/destinations.csv

# Raw inputs: the Puerto Rico data kept in the repository (data/puerto-rico, verified against
# its MANIFEST.csv), downloads or the user's own files (docs/data-sources.md).
data:
  source: mirror
  mirror: data/puerto-rico
  # data.source: files reads these (paths relative to the project root)
  files:
    roads: null
    roads_attribute: highway
    elevation: null
    land: null
    contours: null
  http:
    timeout_s: 60
    retries: 3
    backoff_s: 2
  download:
    elevation: auto
    copernicus_url: "https://copernicus-dem-30m.s3.amazonaws.com/Copernicus_DSM_COG_10_{tile}_DEM/Copernicus_DSM_COG_10_{tile}_DEM.tif"
    elevation_url: "https://prd-tnm.s3.amazonaws.com/StagedProducts/Elevation/1/TIFF/current/{tile}/USGS_1_{tile}.tif"
    land: null
    contours: null
    overpass_url: https://overpass-api.de/api
    overpass_timeout_s: 180
    use_cache: true
    cache_folder: resources/cache/osmnx
  # OSM highway classes read (docs/model.md section 2): the four weighted classes of
  # field.importance and their *_link ramps (a link takes its parent's weight unless
  # field.importance lists it). tertiary and residential are left out: the paper weights four
  # classes, and residential streets would make most built-up cells road cells. To keep one,
  # list it here and give it a weight in field.importance.
  highway_classes: [motorway, motorway_link, trunk, trunk_link, primary, primary_link,
                    secondary, secondary_link]

# The field (docs/model.md section 2).
field:
  # Puerto Rico's Albers (National Atlas); for another region, auto: an Albers equal-area
  # CRS centred on region.bbox (docs/model.md section 2).
  crs: "+proj=aea +lat_0=15 +lon_0=-66.5 +lat_1=8 +lat_2=18 +x_0=0 +y_0=0 +datum=NAD83 +units=m +no_defs"
  cell_size_m: 100
  margin_m: 2000
  road_buffer_m: 50
  # Weight per OSM highway class (the paper's series); a class not listed weighs 0, a
  # *_link its parent's. Puerto Rico's mirror has no primary way.
  importance:
    motorway: 2.0
    trunk: 1.7320508075688772      # sqrt(3)
    primary: 1.4142135623730951    # sqrt(2)
    secondary: 1.0
  contour_attribute: Contour
  fill_max_distance_m: 1000
  no_fly: null

# The fleet tables and rules (docs/model.md sections 1 and 3-5).
fleet:
  drones: config/fleet/drones.csv
  bays: config/fleet/bays.csv
  packages: config/fleet/packages.csv
  container: config/fleet/container.csv
  mdc_factor: 1.3
  range_model: round_trip
  # Speed of every range and reach (docs/model.md section 3): flown, the plans' ground speed
  # min(drone speed, missions.max_speed_ms); catalogue, the drone table's (the paper's reading).
  range_speed: flown
  tight_margin_km: 1.0
  spares_factor: 2
  tethered_per_base: 2
  # What each container ships (docs/model.md section 14): paper, the fewest drones and then
  # medicine until full; recommended, results/tradeoffs/recommendation.csv's mix per base.
  fill: paper

# Base placement (docs/model.md section 5).
bases:
  k_max: 3
  road_points: 2000
  destination_weight: 1.0
  weight_growth: 2.0
  max_reweights: 8
  kmeans_n_init: 10

# Walks (docs/model.md section 6): an experiment is walks.defaults with its own keys.
walks:
  mfd_km: null
  gamma_distance: travelled
  max_proposals: 100000
  best_routes: 10
  defaults:
    model: modified
    alpha: {mean: 0.5, variance: 0.7}
    beta: {mean: 0.5, variance: 0.05}
    K: 8
    decay: 0.5
    walkers_per_base: 10000
    walkers_per_shard: 5000
  experiments:
    preliminary: {model: preliminary, alpha: 0.2, beta: 0.3}
    modified: {}
    k4: {K: 4}
    k12: {K: 12}
  run: [preliminary, modified, k4, k12]

# Route combination and sensitivity (docs/model.md section 8).
analysis:
  top_routes: 300
  fleet_routes: null
  coverage_quantile: 0.9

# Experience learning (docs/model.md section 7).
learning:
  experiment: modified
  train_routes: 300
  mix: 0.5
  walkers_per_base: 10000
  hidden: 16
  epochs: 20
  batch_routes: 32
  learning_rate: 0.01
  validation_share: 0.2

# The optimised reconnaissance planner (docs/model.md section 9).
planner:
  routes: null
  reserve_share: 0.0
  time_limit_s: 60
  iteration_limit: null
  exact_radius_m: 3000
  progress_s: [5, 10, 15, 20, 30, 40]
  compare_experiment: modified

# Exported flight plans.
missions:
  height_m: 50
  max_speed_ms: 20
  min_clearance_m: 30
  altitude_tolerance_m: 15
  max_items: 500

# The reconnaissance campaign over time (docs/model.md section 10): every reconnaissance drone
# flies sorties back to back; hours until the roads within reach are filmed.
campaign:
  source: [planner, walk]
  hours: 24
  turnaround_min: 30
  method: joint
  time_limit_s: 15
  iteration_limit: null
  walk_experiment: modified
  targets: [0.5, 0.8, 0.95]
  start: "2017-09-21T06:00"
  timezone: auto
  windows: daylight
  filmed: null
  # A sortie that would film less than this share of its base's reach is not flown.
  min_new_share: 0.005

# Medical deliveries as an operation (docs/model.md section 13): loads split to reach, paths as
# flown around the no-fly zones, a daily schedule on the drones' timeline, flight plans.
delivery:
  path: flown
  split_loads: true
  reserve_share: 0.1
  windows: campaign
  unload_min: 10
  on_shortfall: warn

# The trade-offs (docs/model.md section 14): container mixes with more reconnaissance drones
# and less stock, k bases compared, the recommended mix and the memo to HELP, Inc.'s CEO.
tradeoff:
  min_supporting_days: 30
  step_drones: 2
  max_drones: 4
  target: 0.8
  time_limit_s: 5
  iteration_limit: null
  k: null  # the numbers of bases compared: 1 to bases.k_max
