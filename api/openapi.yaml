openapi: 3.1.0
info:
  title: eelab
  version: "1"
  summary: Energy efficiency of underwater robots — simulation runs over REST.
  description: |
    Runs simulations of an n-link swimming snake robot and a 6-DOF ROV (Kelasidi, Pettersen &
    Gravdahl, IFAC MCMC 2015), stores completed runs in SQLite, and serves them back.
    Field names carry their units (SI, angles in degrees). Every error is an RFC 9457
    problem document (`application/problem+json`).

    Besides the responses listed per operation, any request can get: 400 for a malformed HTTP
    request, a malformed percent-encoding in the target, a path or query that is not UTF-8 once
    decoded, or a JSON body nested deeper than 64 levels; 403 when its `Host` is not a name of the
    server (DNS rebinding) or, for POST, PUT, PATCH, DELETE and WebSocket upgrades, when its
    `Origin` is neither the server's own nor allowed (`--allowed-hosts`, `--allowed-origins`;
    docs/reliability.md); 405 (with `Allow`) for a method the path
    does not have, 408 when the body does not arrive in time, 431 for headers over 16 KiB, and 503
    (with `Retry-After`) when the server is at its connection limit or the database is busy.
    Paths outside `/api/` serve the dashboard's static files.
  license:
    name: MIT
    identifier: MIT
servers:
  - url: http://127.0.0.1:8080
    description: local server (eelab serve)
  - url: https://{host}:{port}
    description: >-
      a lab server with --tls-cert/--tls-key: HTTPS and WSS on one port, TLS 1.2 or later. A
      non-loopback address with a bearer token is refused without TLS (or --insecure), so that the
      token never crosses a network in clear text.
    variables:
      host: {default: lab.example.org}
      port: {default: "8080"}
tags:
  - name: runs
    description: Simulation runs
  - name: sweeps
    description: Parameter sweeps through the sweep engine
  - name: optimizations
    description: Gait optimisation (docs/optimization.md) on the sweep engine; every evaluation is stored as a run
  - name: meta
    description: Health, version, presets and this document
security:
  - {}
  - bearer: []
paths:
  /api/v1/runs:
    post:
      tags: [runs]
      operationId: createRun
      summary: Queue a simulation run
      description: |
        The body is a run request, as for `eelab simulate`; omitted fields take the paper's defaults
        and unknown fields are errors. Answers 201 with the queued run and its Location. With an
        Idempotency-Key, a repeat of the same request (same normalized request) answers 200 with the
        run the first one created; the same key with a different request is a 409.
      parameters:
        - name: Idempotency-Key
          in: header
          required: false
          description: A repeat with the same key returns the run the first request created.
          schema: {type: string, minLength: 1, maxLength: 200}
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/RunRequest"}
      responses:
        "201":
          description: Queued
          headers:
            Location:
              description: URL of the new run
              schema: {type: string}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Run"}
        "200":
          description: An earlier run with the same Idempotency-Key
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Run"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "409":
          description: The Idempotency-Key was used for a different request
          content:
            application/problem+json:
              schema: {$ref: "#/components/schemas/Problem"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "422": {$ref: "#/components/responses/Invalid"}
        "429":
          description: A paced run (realtime_factor) while the server runs its maximum of paced sessions
          headers:
            Retry-After:
              schema: {type: integer}
          content:
            application/problem+json:
              schema: {$ref: "#/components/schemas/Problem"}
        "503": {$ref: "#/components/responses/Busy"}
    get:
      tags: [runs]
      operationId: listRuns
      summary: List, filter, sort and page through runs
      description: |
        Filters combine with AND. Numeric ranges (`<field>_min`, `<field>_max`) are inclusive and never
        match a run whose field is null (e.g. a result field of an unfinished run); `_min` above `_max`
        is a 422. Sorting breaks ties by id in the same direction and puts nulls last in either
        direction. Pages are keyset pages: pass `next_cursor` as `cursor` with the same filters and
        sort; `total` counts every matching run. Unknown parameters are a 422.
      parameters:
        - {$ref: "#/components/parameters/robot"}
        - {$ref: "#/components/parameters/status"}
        - {$ref: "#/components/parameters/links"}
        - {$ref: "#/components/parameters/pattern"}
        - {$ref: "#/components/parameters/solver_method"}
        - {$ref: "#/components/parameters/sweep_id"}
        - {$ref: "#/components/parameters/tag"}
        - {$ref: "#/components/parameters/q"}
        - {$ref: "#/components/parameters/created_after"}
        - {$ref: "#/components/parameters/created_before"}
        - {$ref: "#/components/parameters/links_min"}
        - {$ref: "#/components/parameters/links_max"}
        - {$ref: "#/components/parameters/alpha_deg_min"}
        - {$ref: "#/components/parameters/alpha_deg_max"}
        - {$ref: "#/components/parameters/omega_deg_s_min"}
        - {$ref: "#/components/parameters/omega_deg_s_max"}
        - {$ref: "#/components/parameters/delta_deg_min"}
        - {$ref: "#/components/parameters/delta_deg_max"}
        - {$ref: "#/components/parameters/gamma_deg_min"}
        - {$ref: "#/components/parameters/gamma_deg_max"}
        - {$ref: "#/components/parameters/tau_x_n_min"}
        - {$ref: "#/components/parameters/tau_x_n_max"}
        - {$ref: "#/components/parameters/rtol_min"}
        - {$ref: "#/components/parameters/rtol_max"}
        - {$ref: "#/components/parameters/distance_m_min"}
        - {$ref: "#/components/parameters/distance_m_max"}
        - {$ref: "#/components/parameters/time_s_min"}
        - {$ref: "#/components/parameters/time_s_max"}
        - {$ref: "#/components/parameters/energy_j_min"}
        - {$ref: "#/components/parameters/energy_j_max"}
        - {$ref: "#/components/parameters/cot_min"}
        - {$ref: "#/components/parameters/cot_max"}
        - {$ref: "#/components/parameters/mean_power_w_min"}
        - {$ref: "#/components/parameters/mean_power_w_max"}
        - {$ref: "#/components/parameters/mean_speed_m_s_min"}
        - {$ref: "#/components/parameters/mean_speed_m_s_max"}
        - {$ref: "#/components/parameters/energy_balance_residual_min"}
        - {$ref: "#/components/parameters/energy_balance_residual_max"}
        - {$ref: "#/components/parameters/sort"}
        - {$ref: "#/components/parameters/limit"}
        - {$ref: "#/components/parameters/cursor"}
        - name: include
          in: query
          required: false
          description: "`documents`: also read each run's documents (the items are the same summaries)"
          schema: {type: string, enum: [documents]}
      responses:
        "200":
          description: One page of run summaries
          content:
            application/json:
              schema: {$ref: "#/components/schemas/RunPage"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "422": {$ref: "#/components/responses/Invalid"}
  /api/v1/runs/export:
    get:
      tags: [runs]
      operationId: exportRuns
      summary: Export the summaries of the filtered runs as CSV or JSON Lines
      description: |
        Every run matching the filters, in the sort order (no paging: `limit`, `cursor` and `include`
        are a 422). CSV: one header row (the summary fields, then `request.<path>` for every parameter
        of the normalized requests), then one row per run, CRLF line ends, RFC 4180 quoting.
        JSON Lines: one summary object per line with `request` (normalized) and `result`.
      parameters:
        - name: format
          in: query
          required: false
          schema: {type: string, enum: [csv, jsonl], default: csv}
        - {$ref: "#/components/parameters/robot"}
        - {$ref: "#/components/parameters/status"}
        - {$ref: "#/components/parameters/links"}
        - {$ref: "#/components/parameters/pattern"}
        - {$ref: "#/components/parameters/solver_method"}
        - {$ref: "#/components/parameters/sweep_id"}
        - {$ref: "#/components/parameters/tag"}
        - {$ref: "#/components/parameters/q"}
        - {$ref: "#/components/parameters/created_after"}
        - {$ref: "#/components/parameters/created_before"}
        - {$ref: "#/components/parameters/links_min"}
        - {$ref: "#/components/parameters/links_max"}
        - {$ref: "#/components/parameters/alpha_deg_min"}
        - {$ref: "#/components/parameters/alpha_deg_max"}
        - {$ref: "#/components/parameters/omega_deg_s_min"}
        - {$ref: "#/components/parameters/omega_deg_s_max"}
        - {$ref: "#/components/parameters/delta_deg_min"}
        - {$ref: "#/components/parameters/delta_deg_max"}
        - {$ref: "#/components/parameters/gamma_deg_min"}
        - {$ref: "#/components/parameters/gamma_deg_max"}
        - {$ref: "#/components/parameters/tau_x_n_min"}
        - {$ref: "#/components/parameters/tau_x_n_max"}
        - {$ref: "#/components/parameters/rtol_min"}
        - {$ref: "#/components/parameters/rtol_max"}
        - {$ref: "#/components/parameters/distance_m_min"}
        - {$ref: "#/components/parameters/distance_m_max"}
        - {$ref: "#/components/parameters/time_s_min"}
        - {$ref: "#/components/parameters/time_s_max"}
        - {$ref: "#/components/parameters/energy_j_min"}
        - {$ref: "#/components/parameters/energy_j_max"}
        - {$ref: "#/components/parameters/cot_min"}
        - {$ref: "#/components/parameters/cot_max"}
        - {$ref: "#/components/parameters/mean_power_w_min"}
        - {$ref: "#/components/parameters/mean_power_w_max"}
        - {$ref: "#/components/parameters/mean_speed_m_s_min"}
        - {$ref: "#/components/parameters/mean_speed_m_s_max"}
        - {$ref: "#/components/parameters/energy_balance_residual_min"}
        - {$ref: "#/components/parameters/energy_balance_residual_max"}
        - {$ref: "#/components/parameters/sort"}
      responses:
        "200":
          description: One header row and one row per run (CSV), or one JSON object per line
          content:
            text/csv:
              schema: {type: string}
            application/x-ndjson:
              schema: {type: string}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "422": {$ref: "#/components/responses/Invalid"}
  /api/v1/runs/{id}:
    parameters:
      - {$ref: "#/components/parameters/id"}
    get:
      tags: [runs]
      operationId: getRun
      summary: One run, with its progress while running and its result when done
      description: A run reads `completed` (or another final status) only once its result is committed.
      responses:
        "200":
          description: The run
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Run"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
    patch:
      tags: [runs]
      operationId: patchRun
      summary: Set a run's tags and note
      description: Replaces the tags (duplicates are dropped) and/or the note; fields not given stay.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/RunPatch"}
      responses:
        "200":
          description: The updated run
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Run"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "422": {$ref: "#/components/responses/Invalid"}
    delete:
      tags: [runs]
      operationId: deleteRun
      summary: Cancel a queued or running run, or (purge=true) delete a finished one
      description: |
        Without purge: a queued run is cancelled at once, a running one is asked to stop (it reads
        `cancelled` shortly after); a finished run is a 409. With purge=true: a finished run is deleted
        with its documents and samples (204); an unfinished one is a 409.
      parameters:
        - name: purge
          in: query
          required: false
          schema: {type: string, enum: ["true", "false"], default: "false"}
      responses:
        "200":
          description: Cancelled (a queued run) or cancellation requested (a running run)
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Run"}
        "204":
          description: Purged
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "422": {$ref: "#/components/responses/Invalid"}
  /api/v1/runs/{id}/samples:
    parameters:
      - {$ref: "#/components/parameters/id"}
    get:
      tags: [runs]
      operationId: getRunSamples
      summary: The stored time series of a finished run
      description: Columns t_s, x_m, y_m, z_m, roll_deg, pitch_deg, yaw_deg, speed_m_s, power_w, energy_j, distance_m at output.rate_hz. A run that has not finished is a 409.
      parameters:
        - name: format
          in: query
          required: false
          description: "csv, or json (the default; without this parameter `Accept: text/csv` selects CSV)"
          schema: {type: string, enum: [json, csv]}
        - name: every
          in: query
          required: false
          description: Keep every N-th sample (the last one is always kept)
          schema: {type: integer, minimum: 1, maximum: 1000000, default: 1}
      responses:
        "200":
          description: The samples
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Samples"}
            text/csv:
              schema: {type: string}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "422": {$ref: "#/components/responses/Invalid"}
  /api/v1/runs/{id}/control:
    parameters:
      - {$ref: "#/components/parameters/id"}
    post:
      tags: [runs]
      operationId: controlRun
      summary: Pause, resume, stop or change the speed of a running run
      description: "Stop also cancels a queued run. Rate sets a paced session's realtime_factor from now on (the simulated time stays continuous; a `rate` event is streamed); 409 for a run that is not paced. Answers the run after the session took the action."
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              additionalProperties: false
              required: [action]
              properties:
                action: {type: string, enum: [pause, resume, stop, rate]}
                realtime_factor: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "Only with rate (required there): simulated seconds per wall-clock second"}
      responses:
        "200":
          description: The run after the action
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Run"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "422": {$ref: "#/components/responses/Invalid"}
        "503": {$ref: "#/components/responses/Busy"}
  /api/v1/runs/{id}/inputs:
    parameters:
      - {$ref: "#/components/parameters/id"}
    patch:
      tags: [runs]
      operationId: changeRunInputs
      summary: Change the drive of a running run
      description: |
        Snake: new gait values (only those given change), blended in over blend_s (default 0.5 s).
        ROV: a new thrust, as a step. Takes effect at the run's current sim time.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/InputChange"}
      responses:
        "200":
          description: The input event as applied
          content:
            application/json:
              schema: {$ref: "#/components/schemas/InputEvent"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "422": {$ref: "#/components/responses/Invalid"}
        "503": {$ref: "#/components/responses/Busy"}
  /api/v1/runs/{id}/stream:
    parameters:
      - {$ref: "#/components/parameters/id"}
    get:
      tags: [runs]
      operationId: streamRun
      summary: The run's samples and events over a WebSocket
      description: A WebSocket endpoint (Upgrade websocket; see docs/streaming.md); a plain GET gets 426.
      parameters:
        - name: rate_hz
          in: query
          required: false
          schema: {type: number, minimum: 1, maximum: 240, default: 30}
        - name: fields
          in: query
          required: false
          description: Comma-separated subset of pose, links, joints, speed, power, energy (default all)
          schema: {type: string}
        - name: since
          in: query
          required: false
          description: Resume after this state seq (-1 replays from the start)
          schema: {type: integer, minimum: -1}
        - name: encoding
          in: query
          required: false
          schema: {type: string, enum: [json, msgpack], default: json}
      responses:
        "101":
          description: Switching to the WebSocket protocol
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "422": {$ref: "#/components/responses/Invalid"}
        "426":
          description: Not a WebSocket upgrade request
          content:
            application/problem+json:
              schema: {$ref: "#/components/schemas/Problem"}
  /api/v1/sweeps:
    post:
      tags: [sweeps]
      operationId: createSweep
      description: "Expands the axes over the base request, validates every point first (422 naming the field), then runs them on the server's cores. Sweeps run one at a time (--max-sweeps) in the order they came; the others are queued. 503 when --max-pending-sweeps sweeps are queued or running."
      summary: Run a sweep (base request + axes) in the background; every point is stored as a run
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/SweepSpec"}
      responses:
        "201":
          description: Started
          headers:
            Location:
              description: URL of the new sweep
              schema: {type: string}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Sweep"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "422": {$ref: "#/components/responses/Invalid"}
        "503": {$ref: "#/components/responses/Busy"}
    get:
      tags: [sweeps]
      operationId: listSweeps
      description: The 100 newest sweeps with their counts.
      summary: The newest sweeps
      responses:
        "200":
          description: Sweeps, newest first
          content:
            application/json:
              schema:
                type: object
                required: [items]
                properties:
                  items: {type: array, items: {$ref: "#/components/schemas/Sweep"}}
        "401": {$ref: "#/components/responses/Unauthorized"}
  /api/v1/sweeps/{id}:
    parameters:
      - {$ref: "#/components/parameters/id"}
    get:
      tags: [sweeps]
      operationId: getSweep
      description: Counts from the run store; runs/s and the ETA while the sweep runs.
      summary: A sweep's progress (counts, runs/s, ETA)
      responses:
        "200":
          description: The sweep
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Sweep"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
    delete:
      tags: [sweeps]
      operationId: cancelSweep
      description: Stops taking points and interrupts the runs in flight (a queued sweep never starts); 409 when the sweep is neither queued nor running.
      summary: Cancel a running sweep (its finished runs stay stored)
      responses:
        "200":
          description: Cancellation requested; the sweep as it was (its status changes once the runs in flight have stopped)
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Sweep"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
  /api/v1/sweeps/{id}/results:
    parameters:
      - {$ref: "#/components/parameters/id"}
    get:
      tags: [sweeps]
      operationId: getSweepResults
      description: "Each finished point of the grid with its run's summary, in grid order (first axis slowest). Runs are matched to points by request hash; points not finished yet are left out."
      summary: A sweep's runs on its grid (axis values, energy, COT, speed)
      parameters:
        - name: format
          in: query
          description: "json (default) or csv (also chosen by Accept: text/csv): index, one column per axis, run_id, status, message, then the numbers"
          schema: {type: string, enum: [json, csv]}
      responses:
        "200":
          description: The results so far
          content:
            application/json:
              schema: {$ref: "#/components/schemas/SweepResults"}
            text/csv:
              schema: {type: string}
        "422": {$ref: "#/components/responses/Invalid"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
  /api/v1/sweeps/{id}/resume:
    parameters:
      - {$ref: "#/components/parameters/id"}
    post:
      tags: [sweeps]
      operationId: resumeSweep
      description: "Queues a stopped sweep (cancelled, failed, or cut off by a server stop) again to run the points that have no run yet (matched by request hash); its stored runs stay. 409 when it is queued or running, when every point has its run, or for a paper study (start a new one)."
      summary: Resume a stopped sweep
      responses:
        "200":
          description: Queued again
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Sweep"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "503": {$ref: "#/components/responses/Busy"}
  /api/v1/sweeps/{id}/report:
    parameters:
      - {$ref: "#/components/parameters/id"}
    get:
      tags: [sweeps]
      operationId: getPaperReport
      description: "The report of a completed paper study (`eelab paper`'s report.json): 409 while it runs, 404 for a sweep that is not a paper study or did not complete."
      summary: A paper study's report (Tables 2-3, the ROV, the claims)
      responses:
        "200":
          description: The report
          content:
            application/json:
              schema: {$ref: "#/components/schemas/PaperReport"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
  /api/v1/paper:
    post:
      tags: [sweeps]
      operationId: createPaperStudy
      description: "The seed paper's studies (ROV Fig. 2; snake Figs. 3-6, Tables 2-3) from the server's built-in data/paper_grids.json, run as a sweep (docs/sweeps.md, `eelab paper`): 479 runs, or 83 with quick. Every run is stored under the sweep; the report is at the sweep's `report` link once it completes. An empty body means the full studies; the media type is still application/json (without it the answer is 415, so a cross-site no-cors POST starts nothing)."
      summary: Run the paper's studies as a sweep
      requestBody:
        required: false
        content:
          application/json:
            schema: {$ref: "#/components/schemas/PaperRequest"}
      responses:
        "201":
          description: Started
          headers:
            Location:
              description: URL of the new sweep
              schema: {type: string}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Sweep"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "422": {$ref: "#/components/responses/Invalid"}
        "503": {$ref: "#/components/responses/Busy"}
  /api/v1/optimizations:
    post:
      tags: [optimizations]
      operationId: createOptimization
      description: "Validates the problem (422 naming every bad field: unknown paths, min >= max, bounds outside the field's limits, unknown objective or constraint fields, max_evaluations over 10000), then runs it in the background: NLopt (one objective) or pagmo2's NSGA-II (several) on the server's cores, every evaluation stored as a run tagged optimization:{id}. At most 2 optimizations run at once (503 otherwise). The optimizations are kept in memory (the newest 100): a restarted server forgets them, their runs stay."
      summary: Start an optimization (the document `eelab optimize` reads)
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/OptimizationProblem"}
      responses:
        "201":
          description: Started
          headers:
            Location:
              description: URL of the new optimization
              schema: {type: string}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Optimization"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "422": {$ref: "#/components/responses/Invalid"}
        "503": {$ref: "#/components/responses/Busy"}
  /api/v1/optimizations/{id}:
    parameters:
      - {$ref: "#/components/parameters/id"}
    get:
      tags: [optimizations]
      operationId: getOptimization
      description: Progress while it runs (evaluations, best so far, ETA); once finished the result document, as `eelab optimize` prints it.
      summary: An optimization's progress and result
      responses:
        "200":
          description: The optimization
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Optimization"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
    delete:
      tags: [optimizations]
      operationId: cancelOptimization
      description: Stops the search and interrupts the runs in flight; the result then holds the evaluations so far. 409 when it is not running.
      summary: Cancel a running optimization (its evaluations stay stored)
      responses:
        "200":
          description: Cancellation requested; the optimization as it was (its status changes once the search has stopped)
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Optimization"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
  /api/v1/optimizations/{id}/stream:
    parameters:
      - {$ref: "#/components/parameters/id"}
    get:
      tags: [optimizations]
      operationId: streamOptimization
      summary: An optimization's progress over a WebSocket
      description: >-
        A WebSocket endpoint (Upgrade websocket); a plain GET gets 426. Frames (JSON text) -
        {"type":"progress","id","status","progress"} on connecting and after every batch of evaluations
        (progress as in the Optimization document; a slow reader may miss some, then gets a "lag"
        frame), then one {"type":"summary","id","status","progress","links"} when the optimization
        ends, and the server closes with 1000. Client messages get {"type":"error"}: cancel with DELETE.
      responses:
        "101":
          description: Switching to the WebSocket protocol
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "422": {$ref: "#/components/responses/Invalid"}
        "426":
          description: Not a WebSocket upgrade request
          content:
            application/problem+json:
              schema: {$ref: "#/components/schemas/Problem"}
  /api/v1/presets:
    get:
      tags: [meta]
      operationId: getPresets
      summary: The paper's snake and ROV set-ups, ready to POST
      description: Normalized requests (every default filled in), as `eelab simulate --preset NAME --print-request` prints them.
      responses:
        "200":
          description: Presets
          content:
            application/json:
              schema:
                type: object
                required: [snake, rov]
                properties:
                  snake: {$ref: "#/components/schemas/RunRequest"}
                  rov: {$ref: "#/components/schemas/RunRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
  /api/v1/robots:
    get:
      tags: [meta]
      operationId: getRobots
      summary: The robot types, with their request fields
      description: |
        One entry per registered robot type (api/robot_registry.hpp): its name (the request's
        `robot`), the request sections it owns, its stop metrics and defaults, the summary columns
        its runs fill, the keys of its live frames, and its fields with units, defaults (the
        preset's values) and limits, which the dashboard's forms are rendered from.
      responses:
        "200":
          description: Robot types
          content:
            application/json:
              schema: {$ref: "#/components/schemas/RobotTypes"}
        "401": {$ref: "#/components/responses/Unauthorized"}
  /api/v1/health:
    get:
      tags: [meta]
      operationId: getHealth
      summary: Liveness and queue state
      description: Never needs a token.
      security: []
      responses:
        "200":
          description: Healthy
          content:
            application/json:
              schema:
                type: object
                required: [status, queued, running, workers]
                properties:
                  status: {type: string, enum: [ok]}
                  queued: {type: integer, minimum: 0}
                  running: {type: integer, minimum: 0}
                  workers: {type: integer, minimum: 1}
  /api/v1/version:
    get:
      tags: [meta]
      operationId: getVersion
      summary: Release and commit
      description: The same as `eelab --version`; never needs a token.
      security: []
      responses:
        "200":
          description: Version
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Version"}
  /api/v1/openapi.json:
    get:
      tags: [meta]
      operationId: getOpenApi
      summary: This document, as JSON
      description: api/openapi.yaml as compiled into the server; never needs a token.
      security: []
      responses:
        "200":
          description: The OpenAPI document
          content:
            application/json:
              schema: {type: object}
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: >-
        Required on writes when the server runs with --auth-token-file (and on reads with
        --auth-reads). Beyond loopback the server sends and takes it over TLS only (--tls-cert,
        --tls-key) unless started with --insecure.
  parameters:
    id:
      name: id
      in: path
      required: true
      schema: {type: string, minLength: 1, maxLength: 64}
    robot:
      name: robot
      in: query
      required: false
      schema: {type: string, enum: [snake, rov]}
    status:
      name: status
      in: query
      required: false
      schema: {$ref: "#/components/schemas/RunStatus"}
    links:
      name: links
      in: query
      required: false
      description: Snake runs with this many links
      schema: {type: integer, minimum: 0, maximum: 1000000}
    pattern:
      name: pattern
      in: query
      required: false
      schema: {type: string, enum: [lateral, eel, custom]}
    solver_method:
      name: solver_method
      in: query
      required: false
      schema: {type: string, enum: [bdf, adams, rk45, radau]}
    sweep_id:
      name: sweep_id
      in: query
      required: false
      schema: {type: string, minLength: 1, maxLength: 64}
    tag:
      name: tag
      in: query
      required: false
      description: Runs carrying this exact tag
      schema: {type: string, maxLength: 64}
    q:
      name: q
      in: query
      required: false
      description: Free text, a case-insensitive (ASCII) substring of the note or of a tag; empty matches every run
      schema: {type: string, maxLength: 200}
    created_after:
      name: created_after
      in: query
      required: false
      description: Runs created strictly after this time (a date is its midnight UTC)
      schema: {$ref: "#/components/schemas/QueryTime"}
    created_before:
      name: created_before
      in: query
      required: false
      description: Runs created strictly before this time
      schema: {$ref: "#/components/schemas/QueryTime"}
    links_min: {name: links_min, in: query, required: false, schema: {type: number}}
    links_max: {name: links_max, in: query, required: false, schema: {type: number}}
    alpha_deg_min: {name: alpha_deg_min, in: query, required: false, schema: {type: number}}
    alpha_deg_max: {name: alpha_deg_max, in: query, required: false, schema: {type: number}}
    omega_deg_s_min: {name: omega_deg_s_min, in: query, required: false, schema: {type: number}}
    omega_deg_s_max: {name: omega_deg_s_max, in: query, required: false, schema: {type: number}}
    delta_deg_min: {name: delta_deg_min, in: query, required: false, schema: {type: number}}
    delta_deg_max: {name: delta_deg_max, in: query, required: false, schema: {type: number}}
    gamma_deg_min: {name: gamma_deg_min, in: query, required: false, schema: {type: number}}
    gamma_deg_max: {name: gamma_deg_max, in: query, required: false, schema: {type: number}}
    tau_x_n_min: {name: tau_x_n_min, in: query, required: false, schema: {type: number}}
    tau_x_n_max: {name: tau_x_n_max, in: query, required: false, schema: {type: number}}
    rtol_min: {name: rtol_min, in: query, required: false, schema: {type: number}}
    rtol_max: {name: rtol_max, in: query, required: false, schema: {type: number}}
    distance_m_min: {name: distance_m_min, in: query, required: false, schema: {type: number}}
    distance_m_max: {name: distance_m_max, in: query, required: false, schema: {type: number}}
    time_s_min: {name: time_s_min, in: query, required: false, schema: {type: number}}
    time_s_max: {name: time_s_max, in: query, required: false, schema: {type: number}}
    energy_j_min: {name: energy_j_min, in: query, required: false, schema: {type: number}}
    energy_j_max: {name: energy_j_max, in: query, required: false, schema: {type: number}}
    cot_min: {name: cot_min, in: query, required: false, schema: {type: number}}
    cot_max: {name: cot_max, in: query, required: false, schema: {type: number}}
    mean_power_w_min: {name: mean_power_w_min, in: query, required: false, schema: {type: number}}
    mean_power_w_max: {name: mean_power_w_max, in: query, required: false, schema: {type: number}}
    mean_speed_m_s_min: {name: mean_speed_m_s_min, in: query, required: false, schema: {type: number}}
    mean_speed_m_s_max: {name: mean_speed_m_s_max, in: query, required: false, schema: {type: number}}
    energy_balance_residual_min: {name: energy_balance_residual_min, in: query, required: false, schema: {type: number}}
    energy_balance_residual_max: {name: energy_balance_residual_max, in: query, required: false, schema: {type: number}}
    sort:
      name: sort
      in: query
      required: false
      description: A summary field, descending with a leading "-" (e.g. -cot); ties by id, nulls last.
      schema:
        type: string
        default: -created_at
        enum: [id, -id, created_at, -created_at, started_at, -started_at, finished_at, -finished_at,
               links, -links, alpha_deg, -alpha_deg, omega_deg_s, -omega_deg_s, delta_deg, -delta_deg,
               gamma_deg, -gamma_deg, tau_x_n, -tau_x_n, rtol, -rtol, distance_m, -distance_m, time_s, -time_s,
               energy_j, -energy_j, cot, -cot, mean_power_w, -mean_power_w, mean_speed_m_s, -mean_speed_m_s,
               energy_balance_residual, -energy_balance_residual]
    limit:
      name: limit
      in: query
      required: false
      schema: {type: integer, minimum: 1, maximum: 500, default: 50}
    cursor:
      name: cursor
      in: query
      required: false
      description: Opaque; the next_cursor of the previous page (same filters and sort)
      schema: {type: string, minLength: 1, maxLength: 512}
  responses:
    BadRequest:
      description: Malformed JSON or request
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Unauthorized:
      description: Missing or wrong bearer token
      headers:
        WWW-Authenticate:
          schema: {type: string}
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    NotFound:
      description: No such resource
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Conflict:
      description: The run's state does not allow this
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    TooLarge:
      description: Body over the limit
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    UnsupportedMediaType:
      description: The body must be application/json
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Invalid:
      description: Invalid fields or parameters; every one is listed with its value and limit
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Busy:
      description: The run queue is full
      headers:
        Retry-After:
          schema: {type: integer}
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
  schemas:
    QueryTime:
      type: string
      description: ISO 8601, YYYY-MM-DD or YYYY-MM-DDTHH:MM[:SS[.fraction]] with Z or ±HH:MM
      pattern: "^[0-9]{4}-[0-9]{2}-[0-9]{2}([Tt ][0-9]{2}:[0-9]{2}(:[0-9]{2}([.,][0-9]+)?)?([Zz]|[+-][0-9]{2}:[0-9]{2}))?$"
    Problem:
      type: object
      description: RFC 9457 problem details
      required: [type, title, status]
      properties:
        type: {type: string}
        title: {type: string}
        status: {type: integer, minimum: 400, maximum: 599}
        detail: {type: string}
        errors:
          type: array
          items:
            type: object
            required: [field, value, limit]
            properties:
              field: {type: string}
              value: {}
              limit: {type: string}
    RobotTypes:
      type: object
      required: [robots]
      properties:
        robots:
          type: array
          minItems: 1
          items: {$ref: "#/components/schemas/RobotType"}
    RobotType:
      type: object
      required: [name, title, sections, metrics, default_metric, default_max_time_s, summary_columns, frame_keys, hello_keys, fields]
      properties:
        name: {type: string, description: "The request's robot, e.g. snake"}
        title: {type: string}
        sections: {type: array, items: {type: string}, description: Top-level request sections of this robot}
        metrics: {type: array, items: {type: string}, description: "Its choices of stop.metric"}
        default_metric: {type: string}
        default_max_time_s: {type: number}
        summary_columns: {type: array, items: {type: string}, description: The run-list columns its runs fill}
        frame_keys:
          type: array
          description: Keys of its live state frames, with the ?fields= group that selects each
          items:
            type: object
            required: [key, group]
            properties:
              key: {type: string}
              group: {type: string, enum: [pose, links, joints]}
        hello_keys: {type: array, items: {type: string}}
        fields:
          type: array
          items: {$ref: "#/components/schemas/RobotField"}
    RobotField:
      type: object
      required: [path, key, label, unit, type, form, default]
      properties:
        path: {type: string, description: "Dotted request path, as problem+json errors name it"}
        key: {type: string}
        label: {type: string}
        unit: {type: string}
        type: {type: string, enum: [number, integer, choice, list, vector, matrix]}
        form: {type: boolean, description: "On the new-run form (false: an advanced field)"}
        default: {description: "The preset's value (any JSON)"}
        minimum: {type: [number, "null"]}
        maximum: {type: [number, "null"]}
        exclusive_minimum: {type: boolean}
        exclusive_maximum: {type: boolean}
        choices:
          type: array
          items:
            type: object
            required: [value, label]
            properties:
              value: {type: string}
              label: {type: string}
        parts:
          type: array
          items:
            type: object
            required: [label, unit]
            properties:
              label: {type: string}
              unit: {type: string}
        legend: {type: string}
        when:
          type: object
          required: [path, equals]
          properties:
            path: {type: string}
            equals: {type: string}
        length_from:
          type: object
          description: "A list's length: the value at path plus offset; a new list is filled with fill"
          required: [path, offset, fill]
          properties:
            path: {type: string}
            offset: {type: integer}
            fill: {type: number}
        symbol:
          description: "The short name of plots and the event log (\"α\"); a vector: one per element"
          oneOf: [{type: string}, {type: array, items: {type: string}}]
        sweep:
          description: "The values a new sweep axis over the field starts with ({from, to, count} or {list}; first: on a new sweep form); a vector: one per element, null where it is not an axis"
        base:
          description: "A base field of the sweep form: true, or {choices} offering only some of a choice's values"
        live:
          description: "Its slider in the live view, for a field a running session's PATCH /inputs takes: {min, max, step, id, blend_s, label}; a vector: one per element, null where none"
        axis: {type: string, description: "The sweep axis's short name when not the path"}
    RunStatus:
      type: string
      enum: [queued, running, completed, time_limit, diverged, failed, cancelled]
    Version:
      type: object
      required: [release, commit]
      properties:
        release: {type: string}
        commit: {type: string}
    Vector2:
      type: array
      items: {type: number}
      minItems: 2
      maxItems: 2
    Vector3:
      type: array
      items: {type: number}
      minItems: 3
      maxItems: 3
    Vector6:
      type: array
      items: {type: number}
      minItems: 6
      maxItems: 6
    Matrix6:
      type: array
      items:
        type: array
        items: {type: number, minimum: -1.0e+12, maximum: 1.0e+12}
        minItems: 6
        maxItems: 6
      minItems: 6
      maxItems: 6
    RunRequest:
      type: object
      additionalProperties: false
      description: |
        A run request, version 1 (see `eelab simulate --help`). The sections of the other robot are
        errors (snake, gait for an ROV; rov, thrust, initial for a snake), and so is stop.metric "rise"
        for a snake. Beyond this schema: gait.profile has exactly snake.links - 1 values, rov.M is
        symmetric positive definite, and initial.pose's angles (indices 3..5) are within ±360.
      if:
        properties: {robot: {const: rov}}
        required: [robot]
      then:
        properties:
          snake: false
          gait: false
          events: {items: {required: [thrust], properties: {gait: false, blend_s: false}}}
      else:
        properties:
          rov: false
          thrust: false
          initial: false
          stop:
            properties:
              metric: {not: {const: rise}}
          events: {items: {required: [gait], properties: {thrust: false}}}
      properties:
        robot: {type: string, enum: [snake, rov], default: snake}
        snake:
          type: object
          additionalProperties: false
          properties:
            links: {type: integer, minimum: 2, maximum: 200, default: 10}
            link_length_m: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.28}
            link_mass_kg: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 0.6597}
            ct: {type: number, minimum: 0, maximum: 10000, default: 0.2639}
            cn: {type: number, minimum: 0, maximum: 10000, default: 8.4}
            mu_n: {type: number, minimum: 0, maximum: 10000, default: 0.3958}
            lambda1: {type: number, minimum: 0, maximum: 1000}
            lambda2: {type: number, minimum: 0, maximum: 1000}
            lambda3: {type: number, minimum: 0, maximum: 1000}
            kp: {type: number, minimum: 0, maximum: 1000000, default: 200}
            kd: {type: number, minimum: 0, maximum: 100000, default: 5}
            current_m_s:
              allOf: [{$ref: "#/components/schemas/Vector2"}]
              items: {minimum: -10, maximum: 10}
              description: Ocean current [Vx, Vy] in m/s (default [0, 0])
        gait:
          type: object
          additionalProperties: false
          if:
            properties: {pattern: {const: custom}}
            required: [pattern]
          then:
            required: [profile]
          else:
            properties: {profile: false}
          properties:
            pattern: {type: string, enum: [lateral, eel, custom], default: lateral}
            alpha_deg: {type: number, minimum: -180, maximum: 180, default: 30}
            omega_deg_s: {type: number, exclusiveMinimum: 0, maximum: 3600, default: 120}
            delta_deg: {type: number, minimum: -360, maximum: 360, default: 40}
            gamma_deg: {type: number, minimum: -180, maximum: 180, default: 0}
            profile:
              type: array
              items: {type: number, minimum: -10, maximum: 10}
              description: g(i,n) of each joint, n-1 values; only for the custom pattern
        rov:
          type: object
          additionalProperties: false
          properties:
            mass_kg: {type: number, exclusiveMinimum: 0, maximum: 10000000, default: 3184}
            weight_n: {type: number, minimum: 0, maximum: 1.0e+9, description: "Default mass_kg * 9.81"}
            buoyancy_n: {type: number, minimum: 0, maximum: 1.0e+9, description: "Default mass_kg * 9.81"}
            rg_m:
              allOf: [{$ref: "#/components/schemas/Vector3"}]
              items: {minimum: -100, maximum: 100}
            rb_m:
              allOf: [{$ref: "#/components/schemas/Vector3"}]
              items: {minimum: -100, maximum: 100}
            M:
              allOf: [{$ref: "#/components/schemas/Matrix6"}]
              description: Inertia with added mass; symmetric positive definite
            D: {$ref: "#/components/schemas/Matrix6"}
            coriolis: {type: string, enum: [full, rigid_body], default: full}
        thrust:
          type: object
          additionalProperties: false
          properties:
            tau:
              allOf: [{$ref: "#/components/schemas/Vector6"}]
              items: {minimum: -1.0e+7, maximum: 1.0e+7}
              description: Body-frame thrust [N, N, N, N m, N m, N m]
        initial:
          type: object
          additionalProperties: false
          properties:
            pose:
              allOf: [{$ref: "#/components/schemas/Vector6"}]
              items: {minimum: -1.0e+6, maximum: 1.0e+6}
              description: "[x, y, z m, roll, pitch, yaw deg]; the angles within ±360"
            velocity:
              allOf: [{$ref: "#/components/schemas/Vector6"}]
              items: {minimum: -1.0e+4, maximum: 1.0e+4}
              description: "[u, v, w m/s, p, q, r deg/s]"
        stop:
          type: object
          additionalProperties: false
          properties:
            distance_m: {type: number, exclusiveMinimum: 0, maximum: 100000, default: 4}
            metric: {type: string, enum: [euclidean, x, rise, horizontal, path], description: "Default euclidean (snake), rise (ROV; rise is ROV only)"}
            max_time_s: {type: number, exclusiveMinimum: 0, maximum: 1000000, description: "Default 1000 (snake), 600 (ROV)"}
        solver:
          type: object
          additionalProperties: false
          properties:
            method: {type: string, enum: [bdf, adams, rk45, radau], default: radau, description: "radau: Radau IIA of order 5 (stiff; the default: the fastest and most accurate for the snake at tight tolerances); bdf: CVODES BDF (stiff; the default before 2026-12-23); adams: CVODES Adams; rk45: Dormand-Prince (Boost.Odeint)"}
            rtol: {type: number, minimum: 1.0e-14, exclusiveMaximum: 1, default: 1.0e-8}
            atol: {type: number, minimum: 1.0e-16, maximum: 1, default: 1.0e-8}
            max_step_s: {type: number, minimum: 0, maximum: 1000000, default: 0}
            max_steps: {type: integer, minimum: 1, maximum: 100000000, default: 20000000}
        output:
          type: object
          additionalProperties: false
          properties:
            rate_hz: {type: number, minimum: 0, maximum: 1000, default: 50}
        mission:
          type: object
          additionalProperties: false
          description: |
            Battery and hotel load of a mission; the result then has `endurance` (range and endurance
            on this battery, docs/mission.md). Omitted fields take the defaults shown.
          properties:
            battery_wh: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9, default: 100, description: "Usable battery energy [Wh]"}
            hotel_w: {type: number, minimum: 0, maximum: 1.0e+9, default: 5, description: "Constant electrical load besides propulsion [W]"}
            propulsion_efficiency: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5, description: Electrical to actuator energy}
            regeneration: {type: boolean, default: false, description: "Negative actuator power charges the battery (E = energy_j instead of energy_positive_j)"}
        realtime_factor:
          type: number
          exclusiveMinimum: 0
          maximum: 1000
          description: Paces the run at this many sim seconds per wall second (a live session); absent runs flat out
        events:
          type: array
          maxItems: 1000
          description: Scheduled input changes, in non-decreasing t_s (gait events for a snake, thrust events for an ROV)
          items:
            type: object
            additionalProperties: false
            required: [t_s]
            properties:
              t_s: {type: number, minimum: 0, maximum: 1000000}
              blend_s: {type: number, minimum: 0, maximum: 1000, description: "Snake: blend time (default 0.5)"}
              gait: {$ref: "#/components/schemas/GaitChange"}
              thrust:
                type: object
                additionalProperties: false
                required: [tau]
                properties:
                  tau:
                    allOf: [{$ref: "#/components/schemas/Vector6"}]
                    items: {minimum: -1.0e+7, maximum: 1.0e+7}
    GaitChange:
      type: object
      additionalProperties: false
      description: Gait values that change (the others stay); profile only for the custom pattern
      properties:
        pattern: {type: string, enum: [lateral, eel, custom]}
        alpha_deg: {type: number, minimum: -180, maximum: 180}
        omega_deg_s: {type: number, exclusiveMinimum: 0, maximum: 3600}
        delta_deg: {type: number, minimum: -360, maximum: 360}
        gamma_deg: {type: number, minimum: -180, maximum: 180}
        profile:
          type: array
          items: {type: number, minimum: -10, maximum: 10}
    InputChange:
      type: object
      additionalProperties: false
      description: "Snake: {gait, blend_s}; ROV: {thrust: {tau}}"
      properties:
        gait: {$ref: "#/components/schemas/GaitChange"}
        blend_s: {type: number, minimum: 0, maximum: 1000}
        thrust:
          type: object
          additionalProperties: false
          required: [tau]
          properties:
            tau:
              allOf: [{$ref: "#/components/schemas/Vector6"}]
              items: {minimum: -1.0e+7, maximum: 1.0e+7}
    InputEvent:
      type: object
      required: [event, t_s]
      properties:
        event: {type: string, enum: [inputs]}
        t_s: {type: number}
        blend_s: {type: number}
        gait: {type: object}
        thrust:
          type: object
          properties:
            tau: {$ref: "#/components/schemas/Vector6"}
    RunResult:
      type: object
      required: [status, reached, message, time_s, distance_m, energy_j, energy_abs_j, energy_positive_j,
                 mass_kg, cot, mean_power_w, mean_speed_m_s, max_speed_m_s, energy_balance_residual,
                 energy_balance, solver, final, version, request_hash]
      properties:
        status: {type: string, enum: [completed, time_limit, diverged, cancelled]}
        reached: {type: boolean}
        message: {type: string}
        time_s: {type: number}
        distance_m: {type: number}
        energy_j: {type: number, description: "The paper's signed energy, ∫P dt"}
        energy_abs_j: {type: number}
        energy_positive_j: {type: number}
        mass_kg: {type: number}
        cot: {type: [number, "null"], description: "E/(m g d); null when d <= 0"}
        mean_power_w: {type: number}
        mean_speed_m_s: {type: number}
        max_speed_m_s: {type: number}
        max_forward_speed_m_s: {type: number}
        max_surge_m_s: {type: number}
        energy_balance_residual: {type: number}
        energy_balance:
          type: object
          properties:
            actuator_work_j: {type: number}
            kinetic_rigid_change_j: {type: number}
            kinetic_added_change_j: {type: number}
            potential_change_j: {type: number}
            dissipated_j: {type: number}
        solver:
          type: object
          properties:
            method: {type: string}
            rtol: {type: number}
            atol: {type: number}
            steps: {type: integer}
            rhs_evals: {type: integer}
            jacobian_evals: {type: integer}
            failed_steps: {type: integer}
        final: {type: object, additionalProperties: {type: number}}
        cycle_energy_j: {type: [number, "null"]}
        cycle_power_w: {type: [number, "null"]}
        per_joint_energy_j: {type: array, items: {type: number}}
        per_dof_energy_j: {type: array, items: {type: number}}
        input_events:
          type: array
          description: The input changes of the run (scheduled and live), in request form; POSTing the normalized request with `events` = these replays the run
          items: {type: object}
        endurance:
          type: object
          description: |
            Only with a `mission` in the request. e_p = E / propulsion_efficiency / distance_m (E =
            energy_positive_j, or energy_j with regeneration), e_h = hotel_w / mean_speed_m_s,
            range_m = battery_wh * 3600 / (e_p + e_h), endurance_s = range_m / mean_speed_m_s,
            hotel_share = e_h / (e_p + e_h). Null when the run did not move or e_p + e_h <= 0.
          required: [propulsion_energy_j, propulsion_j_per_m, hotel_j_per_m, total_j_per_m, range_m, endurance_s, hotel_share]
          properties:
            propulsion_energy_j: {type: number}
            propulsion_j_per_m: {type: [number, "null"]}
            hotel_j_per_m: {type: [number, "null"]}
            total_j_per_m: {type: [number, "null"]}
            range_m: {type: [number, "null"]}
            endurance_s: {type: [number, "null"]}
            hotel_share: {type: [number, "null"]}
        version: {$ref: "#/components/schemas/Version"}
        request_hash: {type: string}
    Progress:
      type: object
      required: [sim_time_s, distance_m, energy_j]
      properties:
        sim_time_s: {type: number}
        distance_m: {type: number}
        energy_j: {type: number}
        behind_s: {type: number, description: "Paced runs: how far the simulation lags the wall clock (sim seconds)"}
        paused: {type: boolean}
    Run:
      type: object
      required: [id, status, robot, created_at, request, normalized_request, request_hash, version, tags, note, links]
      properties:
        id: {type: string}
        status: {$ref: "#/components/schemas/RunStatus"}
        robot: {type: string, enum: [snake, rov]}
        created_at: {type: string, format: date-time}
        started_at: {type: [string, "null"], format: date-time}
        finished_at: {type: [string, "null"], format: date-time}
        request: {type: object, description: The request as given}
        normalized_request: {$ref: "#/components/schemas/RunRequest"}
        request_hash: {type: string}
        version: {$ref: "#/components/schemas/Version"}
        progress: {$ref: "#/components/schemas/Progress"}
        result:
          oneOf:
            - {$ref: "#/components/schemas/RunResult"}
            - {type: "null"}
        message: {type: [string, "null"]}
        sweep_id: {type: [string, "null"]}
        tags: {type: array, items: {type: string}}
        note: {type: string}
        links:
          type: object
          required: [self, samples]
          properties:
            self: {type: string}
            samples: {type: string}
    RunSummary:
      type: object
      required: [id, status, robot, created_at]
      properties:
        id: {type: string}
        status: {$ref: "#/components/schemas/RunStatus"}
        robot: {type: string, enum: [snake, rov]}
        created_at: {type: string, format: date-time}
        started_at: {type: [string, "null"]}
        finished_at: {type: [string, "null"]}
        sweep_id: {type: [string, "null"]}
        tags: {type: array, items: {type: string}}
        note: {type: string}
        links: {type: [integer, "null"]}
        pattern: {type: [string, "null"]}
        alpha_deg: {type: [number, "null"]}
        omega_deg_s: {type: [number, "null"]}
        delta_deg: {type: [number, "null"]}
        gamma_deg: {type: [number, "null"]}
        tau_x_n: {type: [number, "null"]}
        solver_method: {type: [string, "null"]}
        rtol: {type: [number, "null"]}
        distance_m: {type: [number, "null"]}
        time_s: {type: [number, "null"]}
        energy_j: {type: [number, "null"]}
        cot: {type: [number, "null"]}
        mean_power_w: {type: [number, "null"]}
        mean_speed_m_s: {type: [number, "null"]}
        energy_balance_residual: {type: [number, "null"]}
        request_hash: {type: string}
        version: {type: string}
    RunPage:
      type: object
      required: [items, total, limit, next_cursor]
      properties:
        items: {type: array, items: {$ref: "#/components/schemas/RunSummary"}}
        total: {type: integer, minimum: 0}
        limit: {type: integer, minimum: 1, maximum: 500}
        next_cursor: {type: [string, "null"]}
    SweepSpec:
      type: object
      description: "A base run request and axes; the Cartesian product of the axes is run (docs/sweeps.md)."
      required: [axes]
      properties:
        base: {type: object}
        axes:
          type: array
          minItems: 1
          items:
            type: object
            required: [path]
            properties:
              path: {type: string, description: "A dotted field path, e.g. gait.alpha_deg or thrust.tau[0]"}
              values: {type: array, minItems: 1, items: {}}
              range:
                type: object
                properties:
                  from: {type: number}
                  to: {type: number}
                  step: {type: number}
                  count: {type: integer}
    Sweep:
      type: object
      required: [id, status, created_at, updated_at, total, done, failed, progress, spec, message, runs, results]
      properties:
        id: {type: string}
        status: {type: string, enum: [queued, running, completed, cancelled, failed]}
        created_at: {type: string}
        updated_at: {type: string}
        total: {type: integer, minimum: 0}
        done: {type: integer, minimum: 0}
        failed: {type: integer, minimum: 0}
        progress: {type: number, minimum: 0, maximum: 1}
        runs_per_s: {type: [number, "null"]}
        eta_s: {type: [number, "null"]}
        spec: {type: object, description: "The sweep spec (axes as value lists), or {study: paper, quick} for a paper study"}
        message: {type: string, description: "Why it failed or was cancelled (empty otherwise)"}
        runs: {type: string, description: "The sweep's runs: /api/v1/runs?sweep_id=..."}
        results: {type: string, description: "The runs on the grid: /api/v1/sweeps/{id}/results"}
        report: {type: string, description: "Paper studies only: /api/v1/sweeps/{id}/report"}
    OptimizationProblem:
      type: object
      additionalProperties: false
      required: [vary]
      description: "An optimization problem (docs/optimization.md). Exactly one of objective and objectives. Beyond this schema: every vary path must be a numeric field of the base request with min < max within the field's own limits; endurance.* objectives need a mission in base; a Pareto front needs max_evaluations >= 2 * method.population."
      properties:
        base: {$ref: "#/components/schemas/RunRequest"}
        vary:
          type: array
          minItems: 1
          maxItems: 16
          items:
            type: object
            additionalProperties: false
            required: [path, min, max]
            properties:
              path: {type: string, minLength: 1, description: "A request field path as for sweeps (links, gait.alpha_deg, thrust.tau[0], mission.hotel_w); integer fields are tried as integers"}
              min: {type: number}
              max: {type: number}
        objective: {type: string, description: "A numeric result field (cot, energy_j, mean_power_w, mean_speed_m_s, endurance.range_m, ...); a leading - maximises it"}
        objectives: {type: array, minItems: 2, maxItems: 4, items: {type: string}, description: Two or more objectives for a Pareto front}
        constraints:
          type: array
          maxItems: 16
          items:
            type: object
            additionalProperties: false
            required: [field]
            properties:
              field: {type: string}
              min: {type: number}
              max: {type: number}
        max_evaluations: {type: integer, minimum: 10, maximum: 10000, default: 300}
        seed: {type: integer, minimum: 0, maximum: 4294967295, default: 1}
        evaluation_rtol: {type: number, minimum: 1.0e-14, exclusiveMaximum: 1, default: 1.0e-6}
        method:
          type: object
          additionalProperties: false
          properties:
            global: {type: string, enum: [crs2_lm, direct_l, isres, mlsl_lds], default: direct_l}
            local: {type: string, enum: [auto, cobyla, bobyqa, none], default: auto}
            global_share: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.2}
            population: {type: integer, minimum: 8, maximum: 1000, multipleOf: 4, default: 24}
    OptimizationEvaluation:
      type: object
      required: [index, x, status, objectives, feasible, constraint_violation, request_hash]
      properties:
        index: {type: integer, minimum: 0}
        x: {type: object, additionalProperties: {type: number}, description: The vary values by path}
        status: {type: string}
        message: {type: string}
        objectives: {type: object, additionalProperties: {type: [number, "null"]}}
        feasible: {type: boolean}
        constraint_violation: {type: number}
        request_hash: {type: string}
        request: {type: [object, "null"]}
        result:
          oneOf:
            - {$ref: "#/components/schemas/RunResult"}
            - {type: "null"}
    OptimizationResult:
      type: object
      required: [best, evaluations, history, optimizer, problem, summary, version]
      properties:
        best:
          description: The best feasible point, re-simulated at the base request's own solver tolerance (null when no point was feasible)
          oneOf:
            - type: object
              required: [x, request, result, status, evaluation]
              properties:
                x: {type: object, additionalProperties: {type: number}}
                request: {type: object}
                request_hash: {type: string}
                result:
                  oneOf:
                    - {$ref: "#/components/schemas/RunResult"}
                    - {type: "null"}
                status: {type: string}
                objectives: {type: object, additionalProperties: {type: [number, "null"]}}
                meets_constraints: {type: boolean}
                evaluation: {$ref: "#/components/schemas/OptimizationEvaluation"}
            - {type: "null"}
        pareto: {type: array, items: {$ref: "#/components/schemas/OptimizationEvaluation"}, description: "Several objectives: the non-dominated feasible evaluations, sorted by the first objective"}
        evaluations: {type: array, items: {$ref: "#/components/schemas/OptimizationEvaluation"}}
        history: {type: array, items: {type: [number, "null"]}, description: Best feasible value of the first objective after each evaluation}
        optimizer: {type: object, description: "The library, algorithms and their settings"}
        problem: {type: object}
        summary: {type: object}
        version: {$ref: "#/components/schemas/Version"}
    Optimization:
      type: object
      required: [id, status, created_at, problem, progress, runs_tag, links, result]
      properties:
        id: {type: string}
        status: {type: string, enum: [running, completed, cancelled, failed]}
        created_at: {type: string}
        message: {type: string}
        problem: {type: object, description: The problem with its defaults filled in}
        progress:
          type: object
          required: [evaluations, max_evaluations, cache_hits, best, elapsed_s, eta_s]
          properties:
            evaluations: {type: integer, minimum: 0}
            max_evaluations: {type: integer, minimum: 1}
            cache_hits: {type: integer, minimum: 0}
            best: {type: [number, "null"], description: Best feasible value of the first objective so far}
            elapsed_s: {type: number}
            eta_s: {type: [number, "null"]}
        runs_tag: {type: string, description: "The tag of the evaluations' runs: optimization:{id}"}
        links:
          type: object
          properties:
            self: {type: string}
            runs: {type: string}
        result:
          oneOf:
            - {$ref: "#/components/schemas/OptimizationResult"}
            - {type: "null"}
    SweepResults:
      type: object
      required: [sweep_id, status, total, done, axes, rows]
      properties:
        sweep_id: {type: string}
        status: {type: string, enum: [queued, running, completed, cancelled, failed]}
        total: {type: integer, minimum: 0}
        done: {type: integer, minimum: 0}
        axes:
          type: array
          description: Every label of the grid's points (the axis paths; a paper study adds subfigure) with its distinct values in order of first appearance
          items:
            type: object
            required: [path, values]
            properties:
              path: {type: string}
              values: {type: array, items: {}}
        rows:
          type: array
          items:
            type: object
            required: [index, point, run_id, status]
            properties:
              index: {type: integer, minimum: 0, description: Position in the grid}
              point: {type: object, description: "label → value, e.g. {\"gait.alpha_deg\": 20}"}
              run_id: {type: string}
              status: {$ref: "#/components/schemas/RunStatus"}
              message: {type: string}
              time_s: {type: [number, "null"]}
              distance_m: {type: [number, "null"]}
              energy_j: {type: [number, "null"]}
              cot: {type: [number, "null"]}
              mean_power_w: {type: [number, "null"]}
              mean_speed_m_s: {type: [number, "null"]}
              energy_balance_residual: {type: [number, "null"]}
    PaperRequest:
      type: object
      additionalProperties: false
      properties:
        quick: {type: boolean, default: false, description: "Coarse grids (83 runs, tolerances 1e-6): a smoke test, not the reproduction"}
    TableEntry:
      type: object
      required: [max_es_j, min_es_j, max_cot, min_cot]
      properties:
        max_es_j: {type: [number, "null"]}
        min_es_j: {type: [number, "null"]}
        max_cot: {type: [number, "null"]}
        min_cot: {type: [number, "null"]}
    RovStudyRun:
      type: object
      required: [tau_x_n, time_s, max_surge_m_s, mean_speed_m_s, energy_j, cot]
      properties:
        tau_x_n: {type: number}
        time_s: {type: number}
        max_surge_m_s: {type: number}
        mean_speed_m_s: {type: number}
        energy_j: {type: number}
        cot: {type: [number, "null"]}
    PaperReport:
      type: object
      description: "`eelab paper`'s report as data (sweep/paper.hpp report_json); every eelab number is computed from the study's runs, the paper's from data/paper_grids.json."
      required: [quick, version, generated_at, grids_origin, solver, runs, statuses, wall_time_s, rov, tables, table_agreement, snake_runs, claims, markdown]
      properties:
        quick: {type: boolean}
        version: {type: string}
        generated_at: {type: string, format: date-time}
        grids_origin: {type: string}
        solver: {type: string}
        runs: {type: integer, minimum: 0}
        statuses: {type: object, additionalProperties: {type: integer}}
        wall_time_s: {type: number}
        rov:
          type: object
          required: [paper, paper_grid, fine_grid, factor_at_min_tau, factor_at_max_tau, min_cot_physical]
          properties:
            paper:
              type: object
              description: The paper's printed ROV values (sect. 5.3)
              required: [energy_min_j, energy_max_j, cot_min, cot_max, source]
              properties:
                energy_min_j: {type: number}
                energy_max_j: {type: number}
                cot_min: {type: number}
                cot_max: {type: number}
                source: {type: string}
            paper_grid: {type: array, items: {$ref: "#/components/schemas/RovStudyRun"}}
            fine_grid: {type: array, items: {$ref: "#/components/schemas/RovStudyRun"}}
            factor_at_min_tau: {type: [number, "null"], description: The paper's printed minimum energy over eelab's at the lowest thrust}
            factor_at_max_tau: {type: [number, "null"]}
            min_cot_physical: {type: [number, "null"]}
        tables:
          type: array
          description: Tables 2 (lateral undulation) and 3 (eel-like motion), one entry per n and sub-figure
          items:
            type: object
            required: [table, pattern, links, subfigure, figure, paper, eelab]
            properties:
              table: {type: integer}
              pattern: {type: string}
              links: {type: integer}
              subfigure: {type: string}
              figure: {type: string, description: "The paper's figures, e.g. 3a/4a"}
              paper: {$ref: "#/components/schemas/TableEntry"}
              eelab:
                oneOf:
                  - {$ref: "#/components/schemas/TableEntry"}
                  - {type: "null"}
        table_agreement:
          type: object
          required: [entries, median_abs_rel]
          properties:
            entries: {type: integer, minimum: 0}
            median_abs_rel: {type: [number, "null"]}
        snake_runs:
          type: array
          description: Every completed snake run of the study
          items:
            type: object
            required: [links, pattern, subfigure, alpha_deg, omega_deg_s, delta_deg, time_s, energy_j, cot, mean_speed_m_s]
            properties:
              links: {type: integer}
              pattern: {type: string}
              subfigure: {type: string}
              alpha_deg: {type: number}
              omega_deg_s: {type: number}
              delta_deg: {type: number}
              time_s: {type: number}
              energy_j: {type: number}
              cot: {type: [number, "null"]}
              mean_speed_m_s: {type: number}
        claims:
          type: array
          items:
            type: object
            required: [id, claim, against, pass]
            properties:
              id: {type: string}
              claim: {type: string}
              against: {type: [string, "null"], enum: [printed, physical, null], description: "Which ROV values a comparison with the ROV uses"}
              pass: {type: boolean}
        markdown: {type: string, description: The report as report.md}
    RunPatch:
      type: object
      additionalProperties: false
      minProperties: 1
      properties:
        tags:
          type: array
          maxItems: 32
          description: Each tag 1..64 bytes of UTF-8 without control characters; duplicates are dropped
          items: {type: string, minLength: 1, maxLength: 64, pattern: "^[^\\u0000-\\u001F\\u007F]+$"}
        note: {type: string, maxLength: 10000, description: At most 10 000 bytes of UTF-8}
    Samples:
      type: object
      required: [columns, rows]
      properties:
        columns: {type: array, items: {type: string}}
        rows:
          type: array
          items: {type: array, items: {type: number}}
