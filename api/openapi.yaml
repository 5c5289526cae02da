openapi: 3.1.0
info:
  title: flexloads
  version: 0.1.0
  summary: "Gust-loads sensitivity of flexible aircraft, linear against geometrically nonlinear."
  description: |
    Upload a stick model, submit single analyses or sensitivity studies, poll them (or follow
    their server-sent events) and read peaks, time histories, sensitivities and verdicts.

    Long work answers `202 Accepted` with the resource to poll (`Location` header). Every error
    has the shape `Error`: a machine-readable `code`, a message, and for validation errors the
    JSON path of the offending value (`$.components[1].elements[4].section.ei1`) and the list
    of issues. Caller mistakes are 4xx; 5xx means the service itself failed.

    Authentication: `Authorization: Bearer <API key>` (keys from `flexloads keys create`). A
    server bound to loopback without `--require-keys` accepts requests without a key as the
    tenant `local`. Every model, analysis, run and study belongs to the key's tenant; another
    tenant's ids answer 404.

    Units are SI inside; models may declare another consistent unit system and are stored
    converted to SI (the canonical document).
servers:
  - url: /
    description: "The server this document was fetched from (`/v1/openapi.yaml`)."
  - url: "http://{host}:{port}"
    description: "A server started with `flexloads serve --bind HOST:PORT`."
    variables:
      host: { default: 127.0.0.1 }
      port: { default: "8080" }
security:
  - apiKey: []
  - {}
tags:
  - name: models
  - name: analyses
  - name: studies
  - name: queries
  - name: operations
paths:
  /health:
    get:
      tags: [operations]
      summary: "Liveness and database reachability."
      security: [{}]
      responses:
        "200":
          description: "The service and its database answer."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Health" }
        "503": { $ref: "#/components/responses/Error" }
  /metrics:
    get:
      tags: [operations]
      summary: "Prometheus text exposition (requests, queue by status, worker counters)."
      security: [{}]
      responses:
        "200":
          description: "Metrics."
          content:
            text/plain:
              schema: { type: string }
  /v1/openapi.yaml:
    get:
      tags: [operations]
      summary: "This document."
      security: [{}]
      responses:
        "200":
          description: "The OpenAPI contract (YAML text; read as a document it is an OpenAPI 3.1 object)."
          content:
            application/yaml:
              schema:
                type: object
                required: [openapi, info, paths]
                properties:
                  openapi: { type: string, pattern: "^3\\.1\\." }
                  info: { type: object }
                  paths: { type: object }
  /v1/analysis.schema.json:
    get:
      tags: [operations]
      summary: "The JSON Schema of an analysis request (`flexloads schema analysis`)."
      security: [{}]
      responses:
        "200":
          description: "The schema."
          content:
            application/schema+json:
              schema: { type: object }
  /v1/study.schema.json:
    get:
      tags: [operations]
      summary: "The JSON Schema of a study definition (`flexloads schema study`)."
      security: [{}]
      responses:
        "200":
          description: "The schema."
          content:
            application/schema+json:
              schema: { type: object }
  /v1/stick-model.schema.json:
    get:
      tags: [operations]
      summary: "The JSON Schema of a stick model (`flexloads schema stick-model`)."
      security: [{}]
      responses:
        "200":
          description: "The schema."
          content:
            application/schema+json:
              schema: { type: object }
  /v1/models:
    post:
      tags: [models]
      summary: "Upload a stick model, or Nastran bulk data to import (validated, converted to SI, stored once per content hash)."
      description: >-
        The body is a `flexloads/stick-model/1` document, or a `NastranUpload` (`"format": "nastran"`):
        bulk data files imported as `flexloads import nastran` does, INCLUDEs resolved among the files
        sent. A deck that cannot be read or converted answers 422 `invalid_nastran` naming file, line and
        card in `message` and the file's JSON path (`$.files.<name>`, or the mapping's field under
        `$.components`) in `path`.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              oneOf:
                - { $ref: "#/components/schemas/StickModelDocument" }
                - { $ref: "#/components/schemas/NastranUpload" }
      responses:
        "201":
          description: "Stored. `Location` names the model."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Model" }
        "200":
          description: "The tenant already had this model (same canonical content); it is returned."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Model" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "413": { $ref: "#/components/responses/Error" }
        "415": { $ref: "#/components/responses/Error" }
        "422": { $ref: "#/components/responses/Error" }
    get:
      tags: [models]
      summary: "The tenant's models, newest first."
      parameters:
        - $ref: "#/components/parameters/limit"
        - $ref: "#/components/parameters/offset"
      responses:
        "200":
          description: "A page of models."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/ModelList" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
  /v1/models/validate:
    post:
      tags: [models]
      summary: "Validate a stick model (or import Nastran bulk data and validate it) without storing it."
      requestBody:
        required: true
        content:
          application/json:
            schema:
              oneOf:
                - { $ref: "#/components/schemas/StickModelDocument" }
                - { $ref: "#/components/schemas/NastranUpload" }
      responses:
        "200":
          description: "The model is valid; its summary."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Validation" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "413": { $ref: "#/components/responses/Error" }
        "415": { $ref: "#/components/responses/Error" }
        "422": { $ref: "#/components/responses/Error" }
  /v1/models/{id}:
    get:
      tags: [models]
      summary: "A model with its summary (mass, CG, planform, aerodynamics, first modes)."
      parameters: [{ $ref: "#/components/parameters/id" }]
      responses:
        "200":
          description: "The model."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Model" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
  /v1/models/{id}/document:
    get:
      tags: [models]
      summary: "The canonical (SI) stick-model document."
      parameters: [{ $ref: "#/components/parameters/id" }]
      responses:
        "200":
          description: "The document."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StickModelDocument" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
  /v1/analyses:
    post:
      tags: [analyses]
      summary: "Submit one analysis (trim and 1-cos gust response; linear, nonlinear or both)."
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/AnalysisRequest" }
      responses:
        "202":
          description: "Queued (one run per kinematics, shared with identical earlier runs)."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Analysis" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
        "413": { $ref: "#/components/responses/Error" }
        "415": { $ref: "#/components/responses/Error" }
        "422": { $ref: "#/components/responses/Error" }
        "429": { $ref: "#/components/responses/Error" }
    get:
      tags: [analyses]
      summary: "The tenant's analyses, newest first (without run results)."
      parameters:
        - { name: model_id, in: query, schema: { type: string } }
        - $ref: "#/components/parameters/limit"
        - $ref: "#/components/parameters/offset"
      responses:
        "200":
          description: "A page of analyses."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/AnalysisList" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
  /v1/analyses/{id}:
    get:
      tags: [analyses]
      summary: "Status and, when done, per-run peaks and the nonlinear increment Δ = M_NL − M_L."
      parameters: [{ $ref: "#/components/parameters/id" }]
      responses:
        "200":
          description: "The analysis."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Analysis" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
  /v1/analyses/{id}/histories:
    get:
      tags: [analyses]
      summary: "Time histories of one monitoring station (shear, bending, torsion), of the rigid-body states, or of a tip deflection."
      parameters:
        - $ref: "#/components/parameters/id"
        - $ref: "#/components/parameters/station"
        - { name: kinematics, in: query, schema: { type: string, enum: [linear, nonlinear] } }
      responses:
        "200":
          description: "One history per run."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/AnalysisHistories" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
        "409": { $ref: "#/components/responses/Error" }
  /v1/studies:
    post:
      tags: [studies]
      summary: "Submit a sensitivity study (`flexloads/study/1`; `model` is a stored model id or an inline model)."
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/StudyDefinition" }
      responses:
        "202":
          description: "Planned and queued. `Location` names the study."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Study" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
        "413": { $ref: "#/components/responses/Error" }
        "415": { $ref: "#/components/responses/Error" }
        "422": { $ref: "#/components/responses/Error" }
        "429": { $ref: "#/components/responses/Error" }
    get:
      tags: [studies, queries]
      summary: "The tenant's studies, filtered and paged, newest first."
      parameters:
        - { name: status, in: query, schema: { $ref: "#/components/schemas/StudyStatus" } }
        - { name: model_id, in: query, schema: { type: string } }
        - { name: parameter, in: query, description: "A parameter the study varies (e.g. wing_stiffness).", schema: { type: string } }
        - { name: since, in: query, description: "Created at or after: an RFC 3339 date-time or Unix milliseconds.", schema: { type: string } }
        - { name: until, in: query, description: "Created before: an RFC 3339 date-time or Unix milliseconds.", schema: { type: string } }
        - $ref: "#/components/parameters/limit"
        - $ref: "#/components/parameters/offset"
      responses:
        "200":
          description: "A page of studies."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StudyList" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
  /v1/studies/{id}:
    get:
      tags: [studies]
      summary: "Status and progress."
      parameters: [{ $ref: "#/components/parameters/id" }]
      responses:
        "200":
          description: "The study."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Study" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
  /v1/studies/{id}/events:
    get:
      tags: [studies]
      summary: "Server-sent events of progress (`event: progress`, a `Study` as data, every 0.5 s) until `event: end`; the stream also ends when the server shuts down (reconnect)."
      parameters: [{ $ref: "#/components/parameters/id" }]
      responses:
        "200":
          description: "An event stream."
          content:
            text/event-stream:
              schema: { type: string }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
  /v1/studies/{id}/runs:
    get:
      tags: [studies]
      summary: "The study's runs by analysis index of its plan."
      parameters: [{ $ref: "#/components/parameters/id" }]
      responses:
        "200":
          description: "The runs."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StudyRuns" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
  /v1/studies/{id}/results:
    get:
      tags: [studies]
      summary: "Full results of a completed study (design-point peaks, per-parameter series, ζ, checks, ranking)."
      parameters: [{ $ref: "#/components/parameters/id" }]
      responses:
        "200":
          description: "The results."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StudyResults" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
        "409": { $ref: "#/components/responses/Error" }
  /v1/studies/{id}/sensitivities:
    get:
      tags: [studies]
      summary: "Per parameter ζ of the nonlinear increment, prediction error, adequate range and verdict; the ranking."
      parameters: [{ $ref: "#/components/parameters/id" }]
      responses:
        "200":
          description: "Sensitivities and verdicts."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Sensitivities" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
        "409": { $ref: "#/components/responses/Error" }
  /v1/studies/{id}/cancel:
    post:
      tags: [studies]
      summary: "Cancel a running study (its queued runs that nothing else needs are cancelled)."
      parameters: [{ $ref: "#/components/parameters/id" }]
      responses:
        "200":
          description: "The study after the request (already finished studies are unchanged)."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Study" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
  /v1/runs:
    get:
      tags: [queries]
      summary: "The tenant's runs (the queue), newest first."
      parameters:
        - { name: status, in: query, schema: { $ref: "#/components/schemas/RunStatus" } }
        - $ref: "#/components/parameters/limit"
        - $ref: "#/components/parameters/offset"
      responses:
        "200":
          description: "A page of runs."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/RunList" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
  /v1/runs/{id}:
    get:
      tags: [queries]
      summary: "One run with its specification and result."
      parameters: [{ $ref: "#/components/parameters/id" }]
      responses:
        "200":
          description: "The run."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/RunDetail" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
  /v1/runs/{id}/histories:
    get:
      tags: [queries]
      summary: "Time histories of one station of one run."
      parameters:
        - $ref: "#/components/parameters/id"
        - $ref: "#/components/parameters/station"
      responses:
        "200":
          description: "The histories."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StationHistory" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
        "404": { $ref: "#/components/responses/Error" }
        "409": { $ref: "#/components/responses/Error" }
  /v1/aggregates/ranking:
    get:
      tags: [queries]
      summary: "Parameters ranked by their largest prediction error over the tenant's completed studies."
      responses:
        "200":
          description: "The ranking."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Ranking" }
        "400": { $ref: "#/components/responses/Error" }
        "401": { $ref: "#/components/responses/Error" }
        "503": { $ref: "#/components/responses/Error" }
components:
  securitySchemes:
    apiKey:
      type: http
      scheme: bearer
      description: "An API key `flx_<id>_<secret>` from `flexloads keys create`."
  parameters:
    id: { name: id, in: path, required: true, description: "An id the service issued; one that is not UTF-8 after percent-decoding or holds a control character is a 400 (invalid_path).", schema: { type: string } }
    station: { name: station, in: query, required: true, description: "A monitoring station (e.g. wing_root_right: its loads), `rigid_body` (plunge, pitch, roll, yaw and rates since the trimmed state), a lifting-surface tip (e.g. wing_right_tip: its elastic deflection from jig in the body frame), or `tail_downwash` (epsilon, the wing's downwash angle at the horizontal tail in rad).", schema: { type: string } }
    limit: { name: limit, in: query, schema: { type: integer, minimum: 1, maximum: 500, default: 50 } }
    offset: { name: offset, in: query, description: "Rows to skip; a value beyond 2^63 − 1 is a 400 (invalid_query).", schema: { type: integer, format: int64, minimum: 0, maximum: 9223372036854775807, default: 0 } }
  responses:
    Error:
      description: "An error (see `Error.code`)."
      content:
        application/json:
          schema: { $ref: "#/components/schemas/Error" }
  schemas:
    Error:
      type: object
      required: [error]
      additionalProperties: false
      properties:
        error:
          type: object
          required: [code, message]
          additionalProperties: false
          properties:
            code:
              type: string
              description: >-
                malformed_json, invalid_document, unsupported_media_type, body_too_large,
                unreadable_body, invalid_model, invalid_nastran, invalid_value, too_large, invalid_query,
                unauthorized, not_found, no_route, method_not_allowed, unknown_station,
                not_ready, no_results, quota_exceeded, store_unavailable, request_timeout, internal.
            message: { type: string }
            path: { type: string, description: JSON path of the offending value. }
            issues:
              type: array
              items: { $ref: "#/components/schemas/Issue" }
    Issue:
      type: object
      description: "One problem of a document, as `flexloads run|study|model validate` print it: `path: expected …, found … [code]`."
      required: [path, code, expected, found]
      additionalProperties: false
      properties:
        path: { type: string, description: "JSON path of the offending value, e.g. `$.flight.density`." }
        code:
          type: string
          description: >-
            Stable machine code: for a document that is not of its format malformed_json,
            wrong_type, missing_field, unknown_field, duplicate_field, unknown_variant,
            wrong_length, invalid_value; for values out_of_range, not_finite, unknown_schema,
            empty_list, bounds_order, not_multiple_of_step, too_many_points,
            scheme_out_of_range, invalid_name, unknown_component, unknown_mass, invalid_delta,
            delta_makes_model_invalid, invalid_gust, unknown_control_variable,
            unknown_station, unknown_tip, duplicate_monitor; and the model's own codes.
        expected: { type: string, description: "What a valid document has there." }
        found: { type: string, description: "What this document has there." }
    StickModelDocument:
      description: "A `flexloads/stick-model/1` document: the JSON Schema `stick-model.schema.json` (beside this document; `flexloads schema stick-model`), generated from the types."
      $ref: "stick-model.schema.json"
    NastranUpload:
      type: object
      description: >-
        Nastran bulk data to import as a stick model (the CLI's `flexloads import nastran`; docs/nastran.md).
        Every file the decks read is in `files` (name → text); an INCLUDE resolves relative to the including
        file among these names only, never on the server's disk.
      required: [format, files, main]
      additionalProperties: false
      properties:
        format: { const: nastran }
        files:
          type: object
          additionalProperties: { type: string }
          description: "File name (as INCLUDEs name it, e.g. `fem/wing.bdf`) → its text."
        main: { type: string, description: "The deck read first; its INCLUDEs pull in the others." }
        extra:
          type: array
          items: { type: string }
          description: "Further decks merged after `main` (aerodynamic panels, monitoring stations)."
        mass:
          type: array
          items: { type: string }
          description: "Decks of CONM2 cards added to the masses (a mass case)."
        components:
          type: object
          description: "The components mapping document (`--components`): names, kinds, grids, panels, controls, names of what Nastran numbers."
        ignore:
          type: array
          items: { type: string }
          description: "Card names to skip knowingly."
        name: { type: string }
        split:
          type: integer
          minimum: 1
          maximum: 64
          description: "Split every beam into this many equal elements (element-count sensitivity)."
    AnalysisRequest:
      description: "A `flexloads/analysis/1` request; `model` is a stored model id or an inline model. The JSON Schema `analysis.schema.json` (`flexloads schema analysis`)."
      $ref: "analysis.schema.json"
    StudyDefinition:
      description: "A `flexloads/study/1` definition; `model` is a stored model id or an inline model. The JSON Schema `study.schema.json` (`flexloads schema study`)."
      $ref: "study.schema.json"
    Health:
      type: object
      required: [status, database]
      properties:
        status: { const: ok }
        database: { type: string, enum: [sqlite, postgres] }
        workers: { type: [string, "null"] }
    Model:
      type: object
      required: [id, name, content_hash, created_at]
      additionalProperties: false
      properties:
        id: { type: string }
        name: { type: string }
        content_hash: { type: string, description: SHA-256 of the canonical SI document. }
        created_at: { type: string, format: date-time, description: "RFC 3339, UTC." }
        summary: { $ref: "#/components/schemas/ModelSummary" }
        import_warnings:
          type: array
          items: { type: string }
          description: "What a Nastran import noticed (cards not imported, repaired inertia…), file:line: card: message."
    ModelSummary:
      type: object
      description: "Mass, CG, inertia, wing planform, aerodynamic summary, counts and first modes."
      required: [counts]
      properties:
        counts: { type: object }
        aerodynamics: { type: object }
    ModelList:
      allOf: [{ $ref: "#/components/schemas/PageInfo" }]
      type: object
      required: [items]
      properties:
        items: { type: array, items: { $ref: "#/components/schemas/Model" } }
    PageInfo:
      type: object
      required: [total, limit, offset]
      properties:
        total: { type: integer }
        limit: { type: integer }
        offset: { type: integer }
    Validation:
      type: object
      required: [valid, name, warnings, summary]
      additionalProperties: false
      properties:
        valid: { const: true }
        name: { type: string }
        warnings: { type: array, items: { $ref: "#/components/schemas/Issue" } }
        summary: { $ref: "#/components/schemas/ModelSummary" }
        import_warnings: { type: array, items: { type: string } }
    RunStatus:
      type: string
      enum: [queued, running, done, failed, cancelled]
    FailureKind:
      type: string
      description: "What made a run fail: invalid_input (fix the request or model), not_converged, diverged, unstable (past a flutter or divergence speed), beyond_validity (beyond attached flow), worker_lost (its workers died running it), store, internal (a bug: please report it), unclassified (failed before kinds were stored)."
      enum: [invalid_input, not_converged, diverged, unstable, beyond_validity, worker_lost, store, internal, unclassified]
    Run:
      type: object
      required: [run_id, kinematics, status, attempts, created_at, started_at, finished_at]
      properties:
        run_id: { type: integer }
        kinematics: { type: string, enum: [linear, nonlinear] }
        status: { $ref: "#/components/schemas/RunStatus" }
        attempts: { type: integer, description: Claims by workers (more than one after a worker died). }
        created_at: { type: string, format: date-time }
        started_at: { type: [string, "null"], format: date-time }
        finished_at: { type: [string, "null"], format: date-time }
        error: { type: string, description: The stated reason of a failed run. }
        error_kind: { $ref: "#/components/schemas/FailureKind" }
        result: { $ref: "#/components/schemas/RunResult" }
    RunResult:
      type: object
      required: [kinematics, trim, stations, diagnostics]
      properties:
        kinematics: { type: string, enum: [linear, nonlinear] }
        trim: { type: object, description: "Trim report (α, trim variables, the pitch trim variable and its control surfaces with chord fraction, flap effectiveness τ and dc_m/dδ, lift, pitching moment, residuals)." }
        stations:
          type: array
          items:
            type: object
            required: [station, one_g, max, max_time, min, min_time]
            properties:
              station: { type: string }
              one_g: { type: number, description: "1-g out-of-plane bending moment (about the element's z axis, positive bending the tip up) [N·m]" }
              max: { type: number, description: "[N·m]" }
              max_time: { type: number, description: "On the step grid [s]" }
              min: { type: number, description: "[N·m]" }
              min_time: { type: number, description: "On the step grid [s]" }
              in_plane_moment: { $ref: "#/components/schemas/LoadPeaks" }
              torsion: { $ref: "#/components/schemas/LoadPeaks" }
              shear: { $ref: "#/components/schemas/LoadPeaks" }
              fx: { $ref: "#/components/schemas/LoadPeaks", description: "Only at a station with `axes`: force along its x axis [N]; fy, fz likewise" }
              fy: { $ref: "#/components/schemas/LoadPeaks" }
              fz: { $ref: "#/components/schemas/LoadPeaks" }
              mx: { $ref: "#/components/schemas/LoadPeaks", description: "Only at a station with `axes`: moment about its x axis [N·m]; my, mz likewise" }
              my: { $ref: "#/components/schemas/LoadPeaks" }
              mz: { $ref: "#/components/schemas/LoadPeaks" }
        tips:
          type: array
          description: "Elastic tip deflection of every wing and tail tip (body frame, from the jig, positive up) [m]."
          items:
            type: object
            required: [tip, one_g, max, max_time, min, min_time]
            properties:
              tip: { type: string }
              one_g: { type: number }
              max: { type: number }
              max_time: { type: number }
              min: { type: number }
              min_time: { type: number }
        noise_floor:
          type: object
          description: "Values below these magnitudes are reported as 0: 1e-8 (the Newton force tolerance) times the run's largest |moment|, |shear| and |tip deflection|."
          properties:
            relative: { type: number, description: "[-]" }
            moment: { type: number, description: "[N·m]" }
            shear: { type: number, description: "[N]" }
            tip_deflection: { type: number, description: "[m]" }
        units:
          type: object
          description: "Unit of every numeric field with one, keyed by its path in the result (`[]`: each element of an array)."
          additionalProperties: { type: string }
        inputs: { $ref: "#/components/schemas/Provenance" }
        diagnostics:
          type: object
          required: [steps, newton_iterations, worst_residual, wall_time_s, symmetric_half]
          properties:
            steps: { type: integer }
            newton_iterations: { type: integer }
            worst_residual: { type: number }
            wall_time_s: { type: number }
            symmetric_half:
              type: boolean
              description: the whole run solved in the symmetric half of the DOF space (mirror-symmetric aircraft and loads)
    LoadPeaks:
      type: object
      description: "1-g value and extremes over time of one section load (element axes: in-plane bending about y, torsion about x [N·m]; out-of-plane shear along y [N])."
      required: [one_g, max, max_time, min, min_time]
      properties:
        one_g: { type: number }
        max: { type: number }
        max_time: { type: number, description: "[s]" }
        min: { type: number }
        min_time: { type: number, description: "[s]" }
    Provenance:
      type: object
      description: "What a result was computed from and by."
      required: [code_version, model_hash, request_hash]
      properties:
        code_version: { type: string, description: "Crate version, `+commit` when the build set FLEXLOADS_GIT_COMMIT." }
        model_hash: { type: string, description: "SHA-256 of the model's canonical document (its content hash in the store)." }
        request_hash: { type: string, description: "SHA-256 of the request: a run's run key; a study's definition with the model by hash." }
    Monitor:
      type: object
      description: "A monitored quantity of a study: a section load at a station or a tip's deflection."
      required: [quantity, unit]
      properties:
        station: { type: string }
        tip: { type: string }
        quantity: { type: string, enum: [bending_moment, in_plane_moment, torsion, shear, tip_deflection, fx, fy, fz, mx, my, mz] }
        unit: { type: string }
    RunDetail:
      allOf: [{ $ref: "#/components/schemas/Run" }]
      type: object
      required: [spec, model_hash]
      properties:
        spec: { type: object }
        model_hash: { type: string }
    RunList:
      allOf: [{ $ref: "#/components/schemas/PageInfo" }]
      type: object
      required: [items]
      properties:
        items: { type: array, items: { $ref: "#/components/schemas/Run" } }
    Increment:
      type: object
      required: [station, one_g, max, min]
      properties:
        station: { type: string }
        one_g: { type: [number, "null"] }
        max: { type: [number, "null"] }
        min: { type: [number, "null"] }
    Analysis:
      type: object
      required: [id, model_id, status, created_at, request, runs]
      properties:
        id: { type: string }
        model_id: { type: string }
        status: { type: string, enum: [queued, running, done, failed, cancelled] }
        created_at: { type: string, format: date-time }
        request: { $ref: "#/components/schemas/AnalysisRequest" }
        runs: { type: array, items: { $ref: "#/components/schemas/Run" } }
        nonlinear_increment: { type: array, items: { $ref: "#/components/schemas/Increment" } }
    AnalysisList:
      allOf: [{ $ref: "#/components/schemas/PageInfo" }]
      type: object
      required: [items]
      properties:
        items: { type: array, items: { $ref: "#/components/schemas/Analysis" } }
    StationHistory:
      type: object
      required: [run_id, kinematics, station, time, encoding]
      properties:
        run_id: { type: integer }
        kinematics: { type: string, enum: [linear, nonlinear] }
        station: { type: string }
        encoding: { const: float32, description: Values were stored in single precision. }
        time: { type: array, items: { type: number } }
        bending_moment: { type: array, items: { type: number } }
        in_plane_moment: { type: array, items: { type: number } }
        torsion: { type: array, items: { type: number } }
        shear: { type: array, items: { type: number } }
        fx: { type: array, items: { type: number }, description: "Force along the station's own x axis [N] (stations with axes only)" }
        fy: { type: array, items: { type: number }, description: "Force along the station's y axis [N]" }
        fz: { type: array, items: { type: number }, description: "Force along the station's z axis [N]" }
        mx: { type: array, items: { type: number }, description: "Moment about the station's x axis [N·m]" }
        my: { type: array, items: { type: number }, description: "Moment about the station's y axis [N·m]" }
        mz: { type: array, items: { type: number }, description: "Moment about the station's z axis [N·m]" }
        plunge: { type: array, items: { type: number }, description: "[m], positive up" }
        plunge_rate: { type: array, items: { type: number }, description: "[m/s]" }
        pitch: { type: array, items: { type: number }, description: "[rad], positive nose up" }
        pitch_rate: { type: array, items: { type: number }, description: "[rad/s]" }
        roll: { type: array, items: { type: number }, description: "[rad], positive right wing up" }
        yaw: { type: array, items: { type: number }, description: "[rad], positive nose left" }
        deflection: { type: array, items: { type: number }, description: "Tip deflection [m], positive up, body frame, from jig" }
    AnalysisHistories:
      type: object
      required: [analysis_id, station, runs]
      properties:
        analysis_id: { type: string }
        station: { type: string }
        runs: { type: array, items: { $ref: "#/components/schemas/StationHistory" } }
    StudyStatus:
      type: string
      enum: [running, completed, failed, cancelled]
    Progress:
      type: object
      required: [total, queued, running, done, failed, cancelled]
      additionalProperties: false
      properties:
        total: { type: integer }
        queued: { type: integer }
        running: { type: integer }
        done: { type: integer }
        failed: { type: integer }
        cancelled: { type: integer }
    Study:
      type: object
      required: [id, model_id, name, status, parameters, total_runs, shared_runs, created_at, finished_at, progress]
      additionalProperties: false
      properties:
        id: { type: string }
        model_id: { type: string }
        name: { type: string }
        status: { $ref: "#/components/schemas/StudyStatus" }
        parameters: { type: array, items: { type: string } }
        total_runs: { type: integer, description: Unique analyses of the plan. }
        shared_runs: { type: integer, description: Analyses shared between design points of the plan or reused from the tenant's earlier runs. }
        created_at: { type: string, format: date-time }
        finished_at: { type: [string, "null"], format: date-time }
        progress: { $ref: "#/components/schemas/Progress" }
        error: { type: string }
    StudyList:
      allOf: [{ $ref: "#/components/schemas/PageInfo" }]
      type: object
      required: [items]
      properties:
        items: { type: array, items: { $ref: "#/components/schemas/Study" } }
    StudyRuns:
      type: object
      required: [study_id, items]
      properties:
        study_id: { type: string }
        items:
          type: array
          items:
            type: object
            required: [analysis_index, run_id, status, error, error_kind]
            properties:
              analysis_index: { type: integer }
              run_id: { type: integer }
              status: { $ref: "#/components/schemas/RunStatus" }
              error: { type: [string, "null"] }
              error_kind:
                oneOf: [{ $ref: "#/components/schemas/FailureKind" }, { type: "null" }]
    Verdict:
      type: string
      enum: [local sensitivity adequate, nonlinear re-analysis required]
    StudyResults:
      type: object
      required: [study_id, station, results]
      properties:
        study_id: { type: string }
        station: { type: string }
        results:
          type: object
          required: [allowable_error, design_points, parameters, ranking]
          properties:
            allowable_error: { type: number }
            monitor: { $ref: "#/components/schemas/Monitor" }
            design_points: { type: array }
            parameters: { type: array }
            ranking: { type: array }
            further_monitors:
              type: array
              description: "The second and further monitored quantities, each with its design points, parameters and ranking."
              items:
                type: object
                required: [monitor, design_points, parameters, ranking]
                properties:
                  monitor: { $ref: "#/components/schemas/Monitor" }
                  design_points: { type: array }
                  parameters: { type: array }
                  ranking: { type: array }
            units: { type: object, additionalProperties: { type: string } }
            inputs: { $ref: "#/components/schemas/Provenance" }
    Derivative:
      type: [object, "null"]
      properties:
        value: { type: number }
        step: { type: number }
        richardson: { type: object }
    SensitivitySide:
      type: object
      required: [zeta, zeta_linear, zeta_nonlinear, max_error]
      properties:
        zeta: { $ref: "#/components/schemas/Derivative" }
        zeta_linear: { $ref: "#/components/schemas/Derivative" }
        zeta_nonlinear: { $ref: "#/components/schemas/Derivative" }
        max_error: { type: number }
    Sensitivities:
      type: object
      required: [study_id, station, allowable_error, parameters, ranking]
      properties:
        study_id: { type: string }
        station: { type: string }
        monitor: { $ref: "#/components/schemas/Monitor" }
        further_monitors:
          type: array
          items:
            type: object
            required: [monitor, parameters, ranking]
            properties:
              monitor: { $ref: "#/components/schemas/Monitor" }
              parameters: { type: array }
              ranking: { type: array }
        units: { type: object, additionalProperties: { type: string } }
        inputs: { $ref: "#/components/schemas/Provenance" }
        allowable_error: { type: number }
        parameters:
          type: array
          items:
            type: object
            required: [parameter, scheme, positive, negative, max_error, peak_change, adequate_range, verdict]
            properties:
              parameter: { type: string }
              label: { type: [string, "null"] }
              scheme: { type: string, enum: [backward, forward, central] }
              positive: { $ref: "#/components/schemas/SensitivitySide" }
              negative: { $ref: "#/components/schemas/SensitivitySide" }
              max_error: { type: number, description: Largest |Δ − Δ̂| over the range / |M_NL(x₀)|. }
              peak_change: { type: number }
              adequate_range: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }
              verdict: { $ref: "#/components/schemas/Verdict" }
        ranking:
          type: array
          items:
            type: object
            required: [rank, parameter, max_error, peak_change, verdict]
            properties:
              rank: { type: integer }
              parameter: { type: string }
              max_error: { type: number }
              peak_change: { type: number }
              verdict: { $ref: "#/components/schemas/Verdict" }
    Ranking:
      type: object
      required: [studies, items]
      properties:
        studies: { type: integer }
        items:
          type: array
          items:
            type: object
            required: [rank, parameter, studies, reanalysis_required, max_error, mean_max_error]
            properties:
              rank: { type: integer }
              parameter: { type: string }
              studies: { type: integer }
              reanalysis_required: { type: integer }
              max_error: { type: number }
              mean_max_error: { type: number }
