$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  DroneGo workflow configuration. This schema is the one documentation of every key: its
  meaning, unit, allowed values and default (config/config.yaml holds the Puerto Rico defaults,
  equal to docs/model.md). It validates the merged configuration (config/config.yaml and every
  --configfile) when the workflow starts; unknown keys and out-of-range values stop the run,
  naming the key. Relative paths are relative to the project root (the folder that holds the
  Snakefile); absolute paths and http(s) URLs are used as they are.
type: object
additionalProperties: false
required: [run, seed, region, destinations, data, field, fleet, bases, walks, analysis, learning,
           planner, campaign, delivery, tradeoff, missions]
properties:
  seed:
    description: >-
      The one random seed: road-point sampling, the k-means initialisation, every walker's
      random stream and the experience learning derive from it. Default 2019.
    type: integer
    minimum: 0
    maximum: 4294967295
  run:
    description: The run's identity.
    type: object
    additionalProperties: false
    required: [name]
    properties:
      name:
        description: >-
          Label of this scenario in figures and the report (default "Puerto Rico").
        type: string
        minLength: 1
  region:
    description: The area of interest.
    type: object
    additionalProperties: false
    required: [bbox]
    properties:
      bbox:
        description: >-
          Area of interest [west, south, east, north] in lon/lat degrees (EPSG:4326), with
          west < east and south < north. The field covers the land inside it plus
          field.margin_m; download mode fetches the elevation tiles and roads that cover it.
          Default [-67.40, 17.85, -65.50, 18.60] (Puerto Rico's main island).
        type: array
        minItems: 4
        maxItems: 4
        items:
          description: A longitude or latitude in degrees.
          type: number
          minimum: -180
          maximum: 180
  destinations:
    description: >-
      CSV of the delivery locations and their daily demand (docs/model.md section 1): columns
      id, name, lat, lon, MED1, MED2, MED3 (whole packages per day); every destination must lie
      on a land cell of the field. Default config/destinations.csv.
    type: string
    minLength: 1
  data:
    description: Where the raw inputs (elevation, roads, land outline, contours) come from.
    type: object
    additionalProperties: false
    required: [source, mirror, files, http, download, highway_classes]
    properties:
      source:
        description: >-
          "mirror": a local folder with a MANIFEST.csv (data.mirror), every file verified by
          sha256 before it is copied; "download": the internet (Overpass for roads, elevation
          from data.download.elevation, data.download.land and contours as given); "files": the
          user's own files (data.files), no manifest needed; "auto": mirror when data.mirror
          holds a MANIFEST.csv, else download. Default "mirror", so that a missing folder is an
          error rather than a silent download of today's data.
        type: string
        enum: [auto, mirror, download, files]
      files:
        description: >-
          The user's own inputs of data.source = files, paths relative to the project root;
          each file's path, size and sha256 is recorded in the dataset's provenance.json.
        type: object
        additionalProperties: false
        required: [roads, roads_attribute, elevation, land, contours]
        properties:
          roads:
            description: >-
              Roads: an OpenStreetMap extract (.osm.pbf or .osm; its highway ways filtered by
              data.highway_classes) or a vector file (GeoPackage, GeoJSON, Shapefile; any CRS)
              whose road class is the attribute data.files.roads_attribute.
            type: [string, "null"]
            minLength: 1
          roads_attribute:
            description: >-
              The attribute of a non-OSM roads file holding each road's class, the names of
              field.importance (default highway).
            type: string
            minLength: 1
          elevation:
            description: >-
              One or more GeoTIFF DEMs in any CRS (a path, a glob such as dem/*.tif, or a list
              of them), mosaicked and reprojected onto the field, nodata honoured.
            oneOf:
              - {type: "null"}
              - {type: string, minLength: 1}
              - type: array
                minItems: 1
                items:
                  description: A GeoTIFF path or glob.
                  type: string
                  minLength: 1
          land:
            description: >-
              Optional land outline (polygons, any vector format and CRS); null: land from the
              elevation (docs/model.md section 2).
            type: [string, "null"]
            minLength: 1
          contours:
            description: >-
              Optional contour lines (any vector format and CRS; elevation attribute
              field.contour_attribute) that fill land cells without a DEM value.
            type: [string, "null"]
            minLength: 1
      mirror:
        description: >-
          Offline copy of the raw inputs, a folder with MANIFEST.csv, relative to the project
          root (default data/puerto-rico, the Puerto Rico inputs kept in the repository).
        type: string
        minLength: 1
      http:
        description: HTTP settings of every download.
        type: object
        additionalProperties: false
        required: [timeout_s, retries, backoff_s]
        properties:
          timeout_s:
            description: Seconds per request (default 60).
            type: number
            exclusiveMinimum: 0
          retries:
            description: >-
              Extra attempts after a failure (connection error, timeout, HTTP 5xx or 429);
              default 3.
            type: integer
            minimum: 0
            maximum: 20
          backoff_s:
            description: >-
              Pause (seconds) before the first retry, doubled for each further one (default 2).
            type: number
            minimum: 0
      download:
        description: Sources of data.source = download.
        type: object
        additionalProperties: false
        required: [elevation, elevation_url, copernicus_url, land, contours, overpass_url,
                   overpass_timeout_s, use_cache, cache_folder]
        properties:
          elevation:
            description: >-
              Which DEM to download: 3dep (USGS 3DEP 1 arc-second, the United States only),
              copernicus (Copernicus DEM GLO-30, worldwide; tiles that do not exist, open sea,
              are skipped) or auto (default: 3DEP when the region lies inside its coverage,
              else Copernicus).
            type: string
            enum: [auto, 3dep, copernicus]
          elevation_url:
            description: >-
              URL template of the 3DEP tiles, with {tile} for the tile's north-west corner
              (e.g. n19w067); default the USGS 3DEP 1-arc-second GeoTIFF tiles.
            type: string
            pattern: "\\{tile\\}"
          copernicus_url:
            description: >-
              URL template of the Copernicus GLO-30 tiles, with {tile} for the tile's name part
              (e.g. N18_00_W067_00); default the public cloud-optimised GeoTIFFs on AWS.
            type: string
            pattern: "\\{tile\\}"
          land:
            description: >-
              Land outline: path or http(s) URL of a single-file vector layer (GeoPackage,
              GeoJSON, ...). null (default): land is the cells above 0 m connected to the
              region's largest landmass.
            type: [string, "null"]
            minLength: 1
          contours:
            description: >-
              Contour lines (path or URL of a vector layer) used to fill land cells without a DEM
              value; their elevation attribute is field.contour_attribute. null (default): fill
              from the surrounding elevation values.
            type: [string, "null"]
            minLength: 1
          overpass_url:
            description: >-
              Overpass API used by osmnx for the roads (default https://overpass-api.de/api).
            type: string
            pattern: "^https?://"
          overpass_timeout_s:
            description: Seconds per Overpass request (osmnx requests_timeout; default 180).
            type: number
            exclusiveMinimum: 0
          use_cache:
            description: >-
              Keep Overpass answers in cache_folder (osmnx use_cache; default true).
            type: boolean
          cache_folder:
            description: Folder of the osmnx cache (default resources/cache/osmnx).
            type: string
            minLength: 1
      highway_classes:
        description: >-
          OpenStreetMap highway classes retrieved ("*_link" ways take their parent's weight in
          field.importance unless it lists the link). Default: motorway, trunk, primary and
          secondary with their links (tertiary and residential left out, docs/model.md
          section 2).
        type: array
        minItems: 1
        uniqueItems: true
        items:
          description: An OpenStreetMap highway value (lower case, e.g. motorway_link).
          type: string
          pattern: "^[a-z_]+$"
  field:
    description: >-
      The field (docs/model.md section 2): elevation, road importance and land on an equal-area
      grid.
    type: object
    additionalProperties: false
    required: [crs, cell_size_m, margin_m, road_buffer_m, importance, contour_attribute,
               fill_max_distance_m, no_fly]
    properties:
      crs:
        description: >-
          Equal-area projection of the grid (PROJ string or EPSG code), or auto: an Albers
          equal-area projection centred on region.bbox with standard parallels from it (the
          default for a new region). Puerto Rico's config keeps the Albers projection for
          Puerto Rico and the Virgin Islands (the National Atlas CRS).
        type: string
        minLength: 1
      cell_size_m:
        description: Cell edge (m); cell edges snap to multiples of it (default 100).
        type: number
        minimum: 1
        maximum: 10000
      margin_m:
        description: Sea margin (m) around the land (default 2000).
        type: number
        minimum: 0
      road_buffer_m:
        description: The camera films roads within this distance (m) of a cell (default 50).
        type: number
        minimum: 0
      importance:
        description: >-
          Importance weight per road class; classes not listed weigh 0 and where roads overlap
          the highest weight counts. Default motorway 2, trunk sqrt(3), primary sqrt(2),
          secondary 1.
        type: object
        minProperties: 1
        additionalProperties:
          description: The weight of a road class (>= 0).
          type: number
          minimum: 0
      contour_attribute:
        description: >-
          Attribute of the contour layer that holds the elevation in m (default Contour).
        type: string
        minLength: 1
      fill_max_distance_m:
        description: >-
          Without a land outline, DEM voids up to this distance (m) from valid cells are filled
          before land is derived from elevation (default 1000).
        type: number
        minimum: 0
      no_fly:
        description: >-
          No-fly zones: a polygon file (GeoJSON or GeoPackage, any CRS, one or more polygons),
          relative to the project root. Every cell a polygon touches leaves the land the walk,
          the planner and the campaign fly over, and the plans carry the zones as geoFence
          exclusion polygons (default null: none).
        type: [string, "null"]
        minLength: 1
  fleet:
    description: >-
      The fleet (docs/model.md sections 1 and 3-5): the problem's tables (sizes in inches,
      weights in lb, speeds in km/h, times in minutes; columns in config/README.md) and the
      reach and count rules.
    type: object
    additionalProperties: false
    required: [drones, bays, packages, container, mdc_factor, range_model, range_speed,
               tight_margin_km, spares_factor, tethered_per_base, fill]
    properties:
      drones:
        description: CSV of the drone types (default config/fleet/drones.csv).
        type: string
        minLength: 1
      bays:
        description: CSV of the cargo-bay types (default config/fleet/bays.csv).
        type: string
        minLength: 1
      packages:
        description: CSV of the medical package types (default config/fleet/packages.csv).
        type: string
        minLength: 1
      container:
        description: >-
          CSV of the shipping container (first row read; its max_count bounds bases.k_max).
          Default config/fleet/container.csv.
        type: string
        minLength: 1
      mdc_factor:
        description: >-
          k in MDC = k * max payload, the load at which a drone could no longer fly (> 1;
          default 1.3, the paper's).
        type: number
        exclusiveMinimum: 1
      range_model:
        description: >-
          Reach of a destination: "round_trip" (default; 2 r <= D(l): out loaded and back
          empty) or "paper" (r <= D(l), what the paper's base placement implicitly uses).
        type: string
        enum: [round_trip, paper]
      range_speed:
        description: >-
          The speed V of every range, reach and margin (docs/model.md sections 3 and 13):
          flown (default), the plans' ground speed min(drone speed, missions.max_speed_ms);
          catalogue, the drone table's speed (the paper's reading).
        type: string
        enum: [flown, catalogue]
      tight_margin_km:
        description: >-
          A destination whose reach margin (km: reach radius of the base's delivery drone
          minus the distance) is below this is flagged "tight" in the tables, the bases map
          and the report (default 1.0).
        type: number
        minimum: 0
      spares_factor:
        description: >-
          Fleet counts per base are multiplied by this for spares (default 2, the paper's
          doubling).
        type: integer
        minimum: 1
      fill:
        description: >-
          What each container ships (docs/model.md section 14): paper (default), the paper's
          fill (the fewest drones, then medicine until full); recommended, each base's
          recommended mix of results/tradeoffs/recommendation.csv (more reconnaissance
          drones, less stock): the containers, fleet, campaign, deliveries and briefings then
          follow it.
        type: string
        enum: [paper, recommended]
      tethered_per_base:
        description: Tethered communications drones (H) per base (default 2).
        type: integer
        minimum: 0
  bases:
    description: >-
      Base placement (docs/model.md section 5): weighted k-means over road points and
      destinations, for k = 1..k_max; the smallest k that reaches every destination wins.
    type: object
    additionalProperties: false
    required: [k_max, road_points, destination_weight, weight_growth, max_reweights,
               kmeans_n_init]
    properties:
      k_max:
        description: >-
          Largest number of bases (containers) tried (default 3). Must not exceed the number
          of destinations nor the containers available (max_count of fleet.container).
        type: integer
        minimum: 1
      road_points:
        description: >-
          Road cells sampled as k-means points (all of them when there are fewer; default
          2000).
        type: integer
        minimum: 1
      destination_weight:
        description: >-
          The destinations together weigh this many times all road points (default 1.0, the
          paper's 1:1).
        type: number
        exclusiveMinimum: 0
      weight_growth:
        description: >-
          While a destination is out of reach of its centroid, the destinations' weight is
          multiplied by this (> 1; default 2.0) ...
        type: number
        exclusiveMinimum: 1
      max_reweights:
        description: >-
          ... at most this many times (default 8).
        type: integer
        minimum: 0
        maximum: 60
      kmeans_n_init:
        description: k-means restarts (scikit-learn n_init; default 10).
        type: integer
        minimum: 1
  walks:
    description: >-
      The biased random walks (docs/model.md section 6). Settings shared by every experiment
      (mfd_km, gamma_distance, max_proposals, best_routes) stay here; the walk settings of the
      experiments are composed from defaults and each experiment's own keys, and run lists
      the experiments to run.
    type: object
    additionalProperties: false
    required: [mfd_km, gamma_distance, max_proposals, best_routes, defaults, experiments, run]
    properties:
      mfd_km:
        description: >-
          Max flight distance (km) of the reconnaissance drone; null (default): that drone's
          MFD from the drone table (B: 79 km/h * 40 min / 60 = 52.67 km).
        type: [number, "null"]
        exclusiveMinimum: 0
      gamma_distance:
        description: >-
          The d of gamma = alpha * (d / MFD - beta)^3: "travelled" (default; the distance s
          flown so far) or "radial" (the straight distance from the walker to its base).
        type: string
        enum: [travelled, radial]
      max_proposals:
        description: >-
          A walker that has made this many proposals without getting home or exhausted is
          "stalled" (default 100000).
        type: integer
        minimum: 1
      best_routes:
        description: >-
          Feasible routes exported per base and experiment, highest coverage first (default
          10).
        type: integer
        minimum: 1
      defaults:
        description: >-
          The walk settings every experiment shares; each experiment of walks.experiments
          replaces only the keys it gives. All keys are required. Default: the modified model
          with alpha lognormal (mean 0.5, variance 0.7) and beta (0.5, 0.05), K 8, decay 0.5,
          10000 walkers per base in shards of 5000.
        $ref: "#/$defs/experiment"
        required: [model, alpha, beta, K, decay, walkers_per_base, walkers_per_shard]
      experiments:
        description: >-
          Named walk experiments, each giving only the walk settings in which it differs from
          walks.defaults (e.g. k4: {K: 4}); a name is letters, digits, "_" and "-". Defaults:
          preliminary (the preliminary model, alpha 0.2, beta 0.3), modified (the defaults:
          the paper's headline run), k4 and k12 (the modified model with K 4 and 12); each
          states its K.
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
        additionalProperties:
          description: An experiment's own walk settings (a subset of walks.defaults' keys).
          $ref: "#/$defs/experiment"
      run:
        description: >-
          The experiments to run, in this order (figures and tables follow it); each must be
          an experiment of walks.experiments, and learning.experiment one of them. A list, so
          that an override file replaces it whole (default [preliminary, modified, k4, k12]).
        type: array
        minItems: 1
        uniqueItems: true
        items:
          description: The name of an experiment of walks.experiments.
          type: string
  analysis:
    description: Route combination and sensitivity (docs/model.md section 8).
    type: object
    additionalProperties: false
    required: [top_routes, fleet_routes, coverage_quantile]
    properties:
      top_routes:
        description: >-
          Route pairs are searched among this many feasible routes of highest coverage per base
          (default 300).
        type: integer
        minimum: 2
      fleet_routes:
        description: >-
          Routes in each base's fleet set (greedy on union coverage); null (default): the number
          of the base's reconnaissance drones in results/fleet/fleet.csv.
        type: [integer, "null"]
        minimum: 1
      coverage_quantile:
        description: >-
          The lognormal fits of alpha and beta use the feasible routes whose coverage is at or
          above this quantile of the feasible coverage (in [0, 1); default 0.9).
        type: number
        minimum: 0
        exclusiveMaximum: 1
  learning:
    description: >-
      Experience learning (docs/model.md section 7): an Elman network learns the moves of the
      best routes of a first batch (the walks of experiment); a second batch of new walkers is
      then walked on the same seeds without learning, with the network and with a control
      network trained on as many feasible routes drawn at random.
    type: object
    additionalProperties: false
    required: [experiment, train_routes, mix, walkers_per_base, hidden, epochs, batch_routes,
               learning_rate, validation_share]
    properties:
      experiment:
        description: >-
          The first batch: this experiment's walks (one of walks.run); its settings walk the
          second batch (default modified).
        type: string
      train_routes:
        description: >-
          Best feasible routes per base the network learns from (default 300).
        type: integer
        minimum: 2
      mix:
        description: >-
          Proposal = (1 - mix) uniform + mix network, 0 < mix <= 1 (default 0.5).
        type: number
        exclusiveMinimum: 0
        maximum: 1
      walkers_per_base:
        description: >-
          Walkers of the second batch per base, walked once per condition (default 10000).
        type: integer
        minimum: 1
      hidden:
        description: Hidden units of the Elman cell (default 16).
        type: integer
        minimum: 1
        maximum: 256
      epochs:
        description: Passes over the training routes (default 20).
        type: integer
        minimum: 1
      batch_routes:
        description: >-
          Routes per gradient step (backpropagation through time; default 32).
        type: integer
        minimum: 1
      learning_rate:
        description: Adam step size (default 0.01).
        type: number
        exclusiveMinimum: 0
        maximum: 1
      validation_share:
        description: >-
          Share of the routes held out; the epoch with the lowest validation loss is kept (in
          (0, 1); default 0.2).
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
  planner:
    description: >-
      The optimised reconnaissance planner (docs/model.md section 9): per base, the routes of
      its reconnaissance drones as a prize-collecting vehicle-routing problem on the walk's
      field, solved with PyVRP from road-following starting loops.
    type: object
    additionalProperties: false
    required: [routes, reserve_share, time_limit_s, iteration_limit, exact_radius_m, progress_s,
               compare_experiment]
    properties:
      routes:
        description: >-
          Routes of a base's fleet problem; null (default) takes the base's reconnaissance
          drones in results/fleet/fleet.csv (a drone with several roles counts for each in
          equal parts). The single-route problem is always solved beside it.
        type: [integer, "null"]
        minimum: 1
      reserve_share:
        description: >-
          Share of the max flight distance kept in reserve: a planned route is at most
          MFD * (1 - reserve_share) long (default 0, the walk's limit).
        type: number
        minimum: 0
        exclusiveMaximum: 1
      time_limit_s:
        description: >-
          Search wall-clock time (s) per base (default 60): the starting routes and the
          solver together, shared by its single-route and fleet problems in proportion to
          their routes (1 : n; 20 s and 40 s with n = 2); the solver gets what a problem's
          start leaves of its share, at least a tenth. Results then vary slightly from run to
          run.
        type: number
        exclusiveMinimum: 0
      iteration_limit:
        description: >-
          Solver iterations per problem; when set, it stops the solver instead of the time
          limit and the plans are deterministic (default null: the time limit).
        type: [integer, "null"]
        minimum: 1
      exact_radius_m:
        description: >-
          Distances between road cells up to this (m) are exact over-land shortest paths;
          longer ones are the shorter of two flyable paths (through the base, or over a
          500 m lattice), upper bounds within about 1 % (default 3000).
        type: number
        exclusiveMinimum: 0
      progress_s:
        description: >-
          Solver times (s) at which each problem's best solution so far is flown and
          measured, for the coverage-against-solver-time curve; times past a problem's limit
          are skipped, its start (0 s) and end are always measured (default
          [5, 10, 15, 20, 30, 40]).
        type: array
        items:
          description: A solver time (s).
          type: number
          exclusiveMinimum: 0
        minItems: 1
      compare_experiment:
        description: >-
          The walk experiment the plans are compared with in results/plans/summary.csv and
          the report (one of walks.run; default modified).
        type: string
  campaign:
    description: >-
      The reconnaissance campaign over time (docs/model.md section 10): every reconnaissance
      drone of every base flies sorties back to back; the next free drone takes, from its
      base's candidate sorties, the one that films the most road importance no earlier sortie
      filmed. Outputs under results/campaign/{source}/.
    type: object
    additionalProperties: false
    required: [source, hours, turnaround_min, method, time_limit_s, iteration_limit,
               walk_experiment, targets, start, timezone, windows, filmed, min_new_share]
    properties:
      source:
        description: >-
          Where the candidate sorties come from: planner (sorties planned on the field by the
          planner, method campaign.method) or walk (the feasible routes of the walks of
          campaign.walk_experiment, each re-scored on the cells not yet filmed). One source or
          a list; each gets its own campaign (default [planner, walk], compared in the
          report).
        oneOf:
          - {type: string, enum: [planner, walk]}
          - type: array
            items:
              description: A campaign source.
              type: string
              enum: [planner, walk]
            minItems: 1
            uniqueItems: true
      hours:
        description: >-
          The campaign's horizon (h): every sortie lands within it (default 24).
        type: number
        exclusiveMinimum: 0
      turnaround_min:
        description: >-
          Minutes on the ground between a drone's landing and its next take-off (battery swap,
          checks; default 30).
        type: number
        minimum: 0
      method:
        description: >-
          How the planner's candidate sorties of a base are planned: joint (one
          prize-collecting solve whose vehicles are all the sorties the base's drones can fly
          within campaign.hours; default, measured better) or sequential (one single-route
          solve per sortie on the importance the earlier ones left, the solver time shared
          equally).
        type: string
        enum: [joint, sequential]
      time_limit_s:
        description: >-
          Solver wall-clock time (s) of a base's candidate sorties (default 15); recorded in
          the outputs. The planner's other keys (reserve_share, exact_radius_m, routes) apply.
        type: number
        exclusiveMinimum: 0
      iteration_limit:
        description: >-
          Solver iterations per solve; when set, it stops the solver instead of the time
          limit and the campaign is deterministic (default null: the time limit).
        type: [integer, "null"]
        minimum: 1
      walk_experiment:
        description: >-
          The walk experiment whose routes the walk source flies (one of walks.run; default
          modified).
        type: string
      targets:
        description: >-
          Shares of the road importance within reach of the bases whose hours to be filmed
          the summary and the report give (default [0.5, 0.8, 0.95]).
        type: array
        items:
          description: A share, above 0 and at most 1.
          type: number
          exclusiveMinimum: 0
          maximum: 1
        minItems: 1
      start:
        description: >-
          Local date and time of the first possible take-off (ISO 8601, no offset: the time
          zone is campaign.timezone). Hours in the outputs count from it (default
          2017-09-21T06:00, the day after Hurricane Maria's landfall).
        type: string
        pattern: "^[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}(:[0-9]{2})?$"
      timezone:
        description: >-
          The IANA time zone of campaign.start and the local times (e.g. America/Puerto_Rico),
          or auto: the zone at the centre of region.bbox (default auto).
        type: string
        minLength: 1
      windows:
        description: >-
          When sorties may fly: a sortie takes off and lands inside one window. daylight
          (default): civil dawn to civil dusk at the centre of region.bbox on each day; a list
          of daily local windows [HH:MM, HH:MM]; or null: round the clock.
        oneOf:
          - {type: string, enum: [daylight]}
          - {type: "null"}
          - type: array
            minItems: 1
            items:
              description: A daily local window [start, end], start before end (HH:MM).
              type: array
              minItems: 2
              maxItems: 2
              items:
                description: A local time of day, HH:MM.
                type: string
                pattern: "^([01][0-9]|2[0-3]):[0-5][0-9]$"
      filmed:
        description: >-
          Routes already flown, whose cells count as filmed before the campaign (re-planning
          the next day): a file or a list of files, each the campaign's sorties.geojson, any
          LineString file (GeoJSON, GeoPackage; any CRS) or a QGroundControl .plan, or a folder
          of .plan files; relative to the project root (default null: nothing filmed).
        oneOf:
          - {type: "null"}
          - {type: string, minLength: 1}
          - type: array
            minItems: 1
            items:
              description: A file or folder of routes already flown.
              type: string
              minLength: 1
      min_new_share:
        description: >-
          A sortie that would film less than this share of its base's reach (the road
          importance within reach of the base) is not flown and its drone stays free (default
          0.005).
        type: number
        minimum: 0
        exclusiveMaximum: 1
  delivery:
    description: >-
      Medical deliveries as an operation (docs/model.md section 13): each destination's day of
      demand split into sorties within range as flown, scheduled every day of the campaign's
      horizon on the delivery drones' timeline, with flight plans. Outputs under
      results/delivery/.
    type: object
    additionalProperties: false
    required: [path, split_loads, reserve_share, windows, unload_min, on_shortfall]
    properties:
      path:
        description: >-
          The base-to-destination distance of every reach and margin: flown (default), the
          shortest path that stays out of every field.no_fly zone, flown at missions.height_m
          over the terrain with missions.min_clearance_m along every leg, 3-D length (climbs
          and descents counted); straight, the geodesic straight line (the paper's reading).
        type: string
        enum: [flown, straight]
      split_loads:
        description: >-
          Whether a destination's day of demand may be split into several sorties, each
          fitting the bay and the payload and each within range at its own load, fewest
          sorties first (default true); false keeps one sortie per day's demand (the paper's
          reading).
        type: boolean
      reserve_share:
        description: >-
          Share of the battery left after a delivery sortie (out loaded, back empty), in [0, 1)
          (default 0.1).
        type: number
        minimum: 0
        exclusiveMaximum: 1
      windows:
        description: >-
          When delivery sorties may fly: campaign (default: campaign.windows); daylight; night
          (the hours outside the daylight windows); a list of daily local windows
          [HH:MM, HH:MM]; or null: round the clock.
        oneOf:
          - {type: string, enum: [campaign, daylight, night]}
          - {type: "null"}
          - type: array
            minItems: 1
            items:
              description: A daily local window [start, end], start before end (HH:MM).
              type: array
              minItems: 2
              maxItems: 2
              items:
                description: A local time of day, HH:MM.
                type: string
                pattern: "^([01][0-9]|2[0-3]):[0-5][0-9]$"
      unload_min:
        description: >-
          Minutes a delivery drone stays landed at the destination to unload (default 10).
        type: number
        minimum: 0
      on_shortfall:
        description: >-
          A delivery that no split brings within range as flown: warn (default: it is left out
          of the schedule and named in the summary, the report and the briefing) or error
          (the run stops, naming the destination, the path km and the range km).
        type: string
        enum: [warn, error]
  tradeoff:
    description: >-
      The trade-offs (docs/model.md section 14): per base, container mixes from the paper's
      fill to more reconnaissance drones, each flown (deliveries and campaign) as its own job;
      k bases compared; the recommended mix. Outputs under results/tradeoffs/ and the memo
      under results/memo/.
    type: object
    additionalProperties: false
    required: [min_supporting_days, step_drones, max_drones, target, time_limit_s,
               iteration_limit, k]
    properties:
      min_supporting_days:
        description: >-
          The stock floor: days of medicine (the container's supporting days) a mix must keep
          (default 30); the sweep of a base ends before the first mix below it.
        type: number
        minimum: 0
      step_drones:
        description: >-
          Flying reconnaissance drones added per step of the sweep (default 2), each shipped
          with its spares (fleet.spares_factor).
        type: integer
        minimum: 1
      max_drones:
        description: >-
          The most flying reconnaissance drones a base's sweep goes to (default 4, so that the
          default run stays short; null: up to the stock floor or a full container).
        oneOf:
          - {type: integer, minimum: 1}
          - {type: "null"}
      target:
        description: >-
          The share of a base's reach (road importance within reach) the recommended mix
          films soonest (default 0.8); one of campaign.targets.
        type: number
        exclusiveMinimum: 0
        maximum: 1
      time_limit_s:
        description: >-
          Solver time (s) of every pool the trade-offs plan: each base's sweep pool (the
          candidate sorties every mix of the base flies, planned once for its largest mix)
          and the pools of the k compared that are not the run's own (default 5).
        type: number
        exclusiveMinimum: 0
      iteration_limit:
        description: >-
          Solver iterations of every pool the trade-offs plan (null: the time limit decides;
          set, the pools are the same on any machine and the time limit is ignored).
        oneOf:
          - {type: integer, minimum: 1}
          - {type: "null"}
      k:
        description: >-
          The numbers of bases compared, each at most bases.k_max and the number of
          destinations, each placed as the bases stage does and flown with the paper's fill;
          null (default): 1 to bases.k_max (1, 2, 3).
        oneOf:
          - {type: "null"}
          - type: array
            minItems: 1
            uniqueItems: true
            items: {description: A number of bases., type: integer, minimum: 1}
  missions:
    description: The exported flight plans (GeoJSON, KML, QGroundControl).
    type: object
    additionalProperties: false
    required: [height_m, max_speed_ms, min_clearance_m, altitude_tolerance_m, max_items]
    properties:
      height_m:
        description: >-
          Height above ground (m) at which the exported missions fly every waypoint (default
          50).
        type: number
        exclusiveMinimum: 0
        maximum: 500
      max_speed_ms:
        description: >-
          Highest ground speed (m/s) a plan sets (MAV_CMD_DO_CHANGE_SPEED): a drone faster
          than this flies at it, and the campaign's airborne times use it (default 20).
        type: number
        exclusiveMinimum: 0
      min_clearance_m:
        description: >-
          Lowest height (m) above the terrain, sampled along every straight leg of a plan, that
          the leg keeps; waypoints are kept or raised to hold it (default 30).
        type: number
        minimum: 0
      altitude_tolerance_m:
        description: >-
          How far (m) a straight leg may stray from terrain + missions.height_m along it before
          a waypoint is kept in between (default 15).
        type: number
        exclusiveMinimum: 0
      max_items:
        description: >-
          Most mission items a plan may have (PX4's default mission storage: 500); a plan over
          it is an error naming the sortie (default 500).
        type: integer
        minimum: 4
$defs:
  experiment:
    description: >-
      Walk settings of an experiment (docs/model.md section 6). The preliminary model needs
      numbers for alpha and beta, the modified model {mean, variance}; this is checked on the
      resolved settings (walks.defaults with the experiment's own keys).
    type: object
    additionalProperties: false
    properties:
      model:
        description: >-
          "preliminary": alpha and beta are fixed numbers; "modified": alpha and beta are
          drawn for each walker from lognormal laws given by the mean and variance of the
          variable.
        type: string
        enum: [preliminary, modified]
      alpha:
        description: >-
          alpha of gamma = alpha * (d / MFD - beta)^3: a number (preliminary model) or
          {mean, variance} (modified model).
        $ref: "#/$defs/parameter"
      beta:
        description: >-
          beta of gamma (a share of MFD): a number (preliminary model) or {mean, variance}
          (modified model).
        $ref: "#/$defs/parameter"
      K:
        description: >-
          Neighbour rule: 4, 8 or 12 neighbouring cells.
        type: integer
        enum: [4, 8, 12]
      decay:
        description: >-
          lambda, the factor on a walker's importance of a cell it moves into, in (0, 1].
        type: number
        exclusiveMinimum: 0
        maximum: 1
      walkers_per_base:
        description: >-
          Walkers per base (walker indices 0 .. walkers_per_base - 1 at every base).
        type: integer
        minimum: 1
      walkers_per_shard:
        description: >-
          Walkers per shard job: each base's walkers are split into
          ceil(walkers_per_base / walkers_per_shard) jobs; the routes do not depend on it.
        type: integer
        minimum: 1
  parameter:
    description: A walk parameter, fixed (a number > 0) or lognormal ({mean, variance}).
    oneOf:
      - {type: number, exclusiveMinimum: 0}
      - type: object
        additionalProperties: false
        required: [mean, variance]
        properties:
          mean:
            description: Mean of the lognormal variable (> 0).
            type: number
            exclusiveMinimum: 0
          variance:
            description: Variance of the lognormal variable (>= 0).
            type: number
            minimum: 0
