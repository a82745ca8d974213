# DroneGo configuration: the Puerto Rico 2017 scenario.
# Defaults equal ../shared/spec/MODEL.md; workflow/schemas/config.schema.yaml validates this file
# at start (unknown keys and out-of-range values stop the run, naming the key).
# Relative paths are relative to the project root (the folder that holds the Snakefile).

run:
  # Label of this scenario in figures and reports.
  name: Puerto Rico

# The one random seed: k-means initialisation, road-point sampling and (later) every walker's
# random stream derive from it.
seed: 2019

region:
  # Area of interest in lon/lat degrees (EPSG:4326): [west, south, east, north].
  # The field covers the land inside it plus field.margin_m; download mode fetches the
  # elevation tiles and roads that cover it.
  bbox: [-67.40, 17.85, -65.50, 18.60]

# Delivery locations and daily demand (MODEL.md section 1): id, name, lat, lon, MED1, MED2, MED3.
destinations: config/destinations.csv

data:
  # Where raw inputs come from: "mirror" (a local folder with MANIFEST.csv, verified by sha256),
  # "download" (the internet: Overpass for roads, USGS 3DEP for elevation) or "auto"
  # (mirror if data.mirror holds a MANIFEST.csv, else download).
  source: auto
  # Offline copy of the raw inputs (the default is the shared Puerto Rico mirror).
  mirror: ../shared/data/puerto-rico
  # HTTP settings of every download.
  http:
    timeout_s: 60       # seconds per request
    retries: 3          # extra attempts after a failure (connection error, timeout, HTTP 5xx/429)
    backoff_s: 2        # pause before the first retry, doubled for each further one (seconds)
  download:
    # USGS 3DEP 1-arc-second GeoTIFF tiles, named by their north-west corner (e.g. n19w067).
    elevation_url: "https://prd-tnm.s3.amazonaws.com/StagedProducts/Elevation/1/TIFF/current/{tile}/USGS_1_{tile}.tif"
    # Land outline (path or http(s) URL of a single-file vector layer: GeoPackage, GeoJSON, ...).
    # null: land = cells above 0 m connected to the region's largest landmass.
    land: null
    # Contour lines (path or URL) used to fill land cells without a DEM value; null: fill
    # from the surrounding elevation values. Their elevation attribute is field.contour_attribute.
    contours: null
    # Overpass API used by osmnx for the roads.
    overpass_url: https://overpass-api.de/api
    overpass_timeout_s: 180   # seconds (osmnx requests_timeout)
    use_cache: true           # keep Overpass answers in cache_folder (osmnx use_cache)
    cache_folder: resources/cache/osmnx
  # OpenStreetMap highway classes retrieved ("*_link" ways take their parent's weight).
  highway_classes: [motorway, motorway_link, trunk, trunk_link, primary, primary_link,
                    secondary, secondary_link]

field:
  # Equal-area Albers for Puerto Rico and the Virgin Islands (the National Atlas CRS).
  crs: "+proj=aea +lat_0=15 +lon_0=-66.5 +lat_1=8 +lat_2=18 +x_0=0 +y_0=0 +datum=NAD83 +units=m +no_defs"
  cell_size_m: 100      # cell edge (m); cell edges snap to multiples of it
  margin_m: 2000        # sea margin around the land (m)
  road_buffer_m: 50     # the camera films roads within this distance (m)
  # Importance weight per road class; classes not listed weigh 0. Overlaps keep the highest.
  importance:
    motorway: 2.0
    trunk: 1.7320508075688772      # sqrt(3)
    primary: 1.4142135623730951    # sqrt(2)
    secondary: 1.0
  # Attribute of the contour layer that holds the elevation (m).
  contour_attribute: Contour
  # Without a land outline, DEM voids up to this distance (m) from valid cells are filled
  # before land is derived from elevation.
  fill_max_distance_m: 1000

fleet:
  # Problem data of MODEL.md section 1 (sizes in inches, weights in lb, speed km/h, minutes).
  drones: config/fleet/drones.csv
  bays: config/fleet/bays.csv
  packages: config/fleet/packages.csv
  container: config/fleet/container.csv
  # MDC = mdc_factor * max payload: the load at which a drone could no longer fly (paper: 1.3).
  mdc_factor: 1.3
  # Reach of a destination: "round_trip" (2 r <= D(l): out loaded and back empty) or "paper"
  # (r <= D(l), what the paper's base placement implicitly uses).
  range_model: round_trip
  # A destination whose reach margin (km; reach radius of the base's delivery drone minus the
  # distance) is below this is flagged "tight" in the tables, the bases map and the report.
  tight_margin_km: 1.0
  # Fleet counts per base are multiplied by this for spares (paper: doubled).
  spares_factor: 2
  # Tethered drones (H) per base for communications.
  tethered_per_base: 2

bases:
  # Largest number of bases (containers) tried; k = 1..k_max, the smallest that reaches every
  # destination wins. Must not exceed the number of destinations nor the containers available.
  k_max: 3
  # Road cells sampled as k-means points (all of them when there are fewer).
  road_points: 2000
  # Destinations together weigh this many times all road points (1.0 = the paper's 1:1).
  destination_weight: 1.0
  # While a destination is out of reach of its centroid, multiply the destinations' weight ...
  weight_growth: 2.0
  # ... at most this many times.
  max_reweights: 8
  # k-means restarts (scikit-learn n_init).
  kmeans_n_init: 10

walks:
  # Max flight distance of the reconnaissance drone (km); null: that drone's MFD from the drone
  # table (B: 79 km/h * 40 min / 60 = 52.67 km).
  mfd_km: null
  # gamma = alpha * (d / MFD - beta)^3 with d the distance "travelled" (s) or the "radial"
  # straight distance from the walker to its base.
  gamma_distance: travelled
  # A walker that has made this many proposals without getting home or exhausted is "stalled".
  max_proposals: 100000
  # Feasible routes exported per base and experiment (highest coverage first).
  best_routes: 10
  # Named sets of walk settings. model: preliminary (alpha, beta fixed numbers) or modified
  # (alpha, beta lognormal per walker, given by the mean and variance of the variable).
  # K: neighbour rule 4, 8 or 12; decay: lambda, the factor on a walker's importance of a cell
  # it moves into; walkers_per_base and walkers_per_shard set the batch and its split into jobs.
  experiments:
    preliminary:
      model: preliminary
      alpha: 0.2
      beta: 0.3
      K: 8
      decay: 0.5
      walkers_per_base: 10000
      walkers_per_shard: 5000
    modified:
      model: modified
      alpha: {mean: 0.5, variance: 0.7}
      beta: {mean: 0.5, variance: 0.05}
      K: 8
      decay: 0.5
      walkers_per_base: 10000
      walkers_per_shard: 5000
    k4:
      model: modified
      alpha: {mean: 0.5, variance: 0.7}
      beta: {mean: 0.5, variance: 0.05}
      K: 4
      decay: 0.5
      walkers_per_base: 10000
      walkers_per_shard: 5000
    k12:
      model: modified
      alpha: {mean: 0.5, variance: 0.7}
      beta: {mean: 0.5, variance: 0.05}
      K: 12
      decay: 0.5
      walkers_per_base: 10000
      walkers_per_shard: 5000

analysis:
  # Route pairs are searched among this many feasible routes of highest coverage (per base).
  top_routes: 300
  # Routes in each base's fleet set (greedy on union coverage); null: the number of the base's
  # reconnaissance drones in results/fleet/fleet.csv.
  fleet_routes: null
  # Lognormal fits of alpha and beta use the routes whose coverage is at or above this quantile.
  coverage_quantile: 0.9

# Experience learning (MODEL.md section 7): an Elman network learns the moves of the best
# routes of a first batch (the walks of `experiment`); a second batch of new walkers is then
# walked on the same seeds without learning, with the network and with a control network
# trained on as many feasible routes drawn at random.
learning:
  experiment: modified     # first batch: this experiment's walks; its settings walk the second
  train_routes: 300        # best feasible routes per base the network learns from
  mix: 0.5                 # proposal = (1 - mix) uniform + mix network (0 < mix <= 1)
  walkers_per_base: 10000  # second batch per base, walked once per condition
  hidden: 16               # hidden units of the Elman cell
  epochs: 20               # passes over the training routes
  batch_routes: 32         # routes per gradient step (backpropagation through time)
  learning_rate: 0.01      # Adam step size
  validation_share: 0.2    # routes held out; the epoch with the lowest validation loss is kept

missions:
  # Height above ground (m) at which the exported missions fly every waypoint.
  height_m: 50
