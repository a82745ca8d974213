$schema: "https://json-schema.org/draft/2020-12/schema"
description: DroneGo workflow configuration (see config/config.yaml for the meaning of each key)
type: object
additionalProperties: false
required: [run, seed, region, destinations, data, field, fleet, bases, walks, analysis, learning,
           missions]
properties:
  seed: {type: integer, minimum: 0, maximum: 4294967295}
  run:
    type: object
    additionalProperties: false
    required: [name]
    properties:
      name: {type: string, minLength: 1}
  region:
    type: object
    additionalProperties: false
    required: [bbox]
    properties:
      bbox:
        description: "[west, south, east, north] in degrees"
        type: array
        minItems: 4
        maxItems: 4
        items: {type: number, minimum: -180, maximum: 180}
  destinations: {type: string, minLength: 1}
  data:
    type: object
    additionalProperties: false
    required: [source, mirror, http, download, highway_classes]
    properties:
      source: {type: string, enum: [auto, mirror, download]}
      mirror: {type: string, minLength: 1}
      http:
        type: object
        additionalProperties: false
        required: [timeout_s, retries, backoff_s]
        properties:
          timeout_s: {type: number, exclusiveMinimum: 0}
          retries: {type: integer, minimum: 0, maximum: 20}
          backoff_s: {type: number, minimum: 0}
      download:
        type: object
        additionalProperties: false
        required: [elevation_url, land, contours, overpass_url, overpass_timeout_s, use_cache, cache_folder]
        properties:
          elevation_url: {type: string, pattern: "\\{tile\\}"}
          land: {type: [string, "null"], minLength: 1}
          contours: {type: [string, "null"], minLength: 1}
          overpass_url: {type: string, pattern: "^https?://"}
          overpass_timeout_s: {type: number, exclusiveMinimum: 0}
          use_cache: {type: boolean}
          cache_folder: {type: string, minLength: 1}
      highway_classes:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^[a-z_]+$"}
  field:
    type: object
    additionalProperties: false
    required: [crs, cell_size_m, margin_m, road_buffer_m, importance, contour_attribute, fill_max_distance_m]
    properties:
      crs: {type: string, minLength: 1}
      cell_size_m: {type: number, minimum: 1, maximum: 10000}
      margin_m: {type: number, minimum: 0}
      road_buffer_m: {type: number, minimum: 0}
      importance:
        type: object
        minProperties: 1
        additionalProperties: {type: number, minimum: 0}
      contour_attribute: {type: string, minLength: 1}
      fill_max_distance_m: {type: number, minimum: 0}
  fleet:
    type: object
    additionalProperties: false
    required: [drones, bays, packages, container, mdc_factor, range_model, tight_margin_km, spares_factor,
               tethered_per_base]
    properties:
      drones: {type: string, minLength: 1}
      bays: {type: string, minLength: 1}
      packages: {type: string, minLength: 1}
      container: {type: string, minLength: 1}
      mdc_factor: {type: number, exclusiveMinimum: 1}
      range_model: {type: string, enum: [round_trip, paper]}
      tight_margin_km: {type: number, minimum: 0}
      spares_factor: {type: integer, minimum: 1}
      tethered_per_base: {type: integer, minimum: 0}
  bases:
    type: object
    additionalProperties: false
    required: [k_max, road_points, destination_weight, weight_growth, max_reweights, kmeans_n_init]
    properties:
      k_max: {type: integer, minimum: 1}
      road_points: {type: integer, minimum: 1}
      destination_weight: {type: number, exclusiveMinimum: 0}
      weight_growth: {type: number, exclusiveMinimum: 1}
      max_reweights: {type: integer, minimum: 0, maximum: 60}
      kmeans_n_init: {type: integer, minimum: 1}
  walks:
    type: object
    additionalProperties: false
    required: [mfd_km, gamma_distance, max_proposals, best_routes, experiments]
    properties:
      mfd_km: {type: [number, "null"], exclusiveMinimum: 0}
      gamma_distance: {type: string, enum: [travelled, radial]}
      max_proposals: {type: integer, minimum: 1}
      best_routes: {type: integer, minimum: 1}
      experiments:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [model, alpha, beta, K, decay, walkers_per_base, walkers_per_shard]
          properties:
            model: {type: string, enum: [preliminary, modified]}
            alpha: {$ref: "#/$defs/parameter"}
            beta: {$ref: "#/$defs/parameter"}
            K: {type: integer, enum: [4, 8, 12]}
            decay: {type: number, exclusiveMinimum: 0, maximum: 1}
            walkers_per_base: {type: integer, minimum: 1}
            walkers_per_shard: {type: integer, minimum: 1}
          if: {properties: {model: {const: preliminary}}}
          then: {properties: {alpha: {type: number}, beta: {type: number}}}
          else: {properties: {alpha: {type: object}, beta: {type: object}}}
  analysis:
    type: object
    additionalProperties: false
    required: [top_routes, fleet_routes, coverage_quantile]
    properties:
      top_routes: {type: integer, minimum: 2}
      fleet_routes: {type: [integer, "null"], minimum: 1}
      coverage_quantile: {type: number, minimum: 0, exclusiveMaximum: 1}
  learning:
    type: object
    additionalProperties: false
    required: [experiment, train_routes, mix, walkers_per_base, hidden, epochs, batch_routes,
               learning_rate, validation_share]
    properties:
      experiment: {type: string}
      train_routes: {type: integer, minimum: 2}
      mix: {type: number, exclusiveMinimum: 0, maximum: 1}
      walkers_per_base: {type: integer, minimum: 1}
      hidden: {type: integer, minimum: 1, maximum: 256}
      epochs: {type: integer, minimum: 1}
      batch_routes: {type: integer, minimum: 1}
      learning_rate: {type: number, exclusiveMinimum: 0, maximum: 1}
      validation_share: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
  missions:
    type: object
    additionalProperties: false
    required: [height_m]
    properties:
      height_m: {type: number, exclusiveMinimum: 0, maximum: 500}
$defs:
  parameter:
    oneOf:
      - {type: number, exclusiveMinimum: 0}
      - type: object
        additionalProperties: false
        required: [mean, variance]
        properties:
          mean: {type: number, exclusiveMinimum: 0}
          variance: {type: number, minimum: 0}
