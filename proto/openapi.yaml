openapi: 3.1.0
info:
  title: ActionPool REST API
  version: "1"
  description: |
    The REST/JSON API of one robot, served by the gateway service (`actionpool-gateway`, started by
    `actionpool up`) on http://127.0.0.1:8080 by default. The gateway holds no robot state: each
    call becomes a wire request to the service that owns the state (proto/WIRE.md), and that
    service's refusal becomes a problem response (RFC 9457, `application/problem+json`) whose
    `status` follows the error code (`bad_request` 400, `unauthorized` 401, `not_found` 404,
    `conflict` 409, `too_large` 413, `rate_limited` 429, `unavailable` 503, `timeout` 504).
    When the gateway has a bearer token, every POST, PUT and DELETE (except validation) needs
    `Authorization: Bearer <token>`; without it the answer is 401 and nothing changes.
    Request bodies are limited (1 MiB by default), and so is the rate per client address.
    Tasks and Actions belong to a pool; `?pool=` names it (default: the robot's first resource).
servers:
  - url: http://127.0.0.1:8080
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
  schemas:
    Problem:
      type: object
      required: [type, title, status, detail]
      properties:
        type: {type: string, description: "/problems/<code>"}
        title: {type: string}
        status: {type: integer}
        detail: {type: string, description: what is wrong and what to do about it}
        code: {type: string, description: the stable error code (proto/WIRE.md)}
        source: {type: string}
    StartTask:
      type: object
      description: exactly one of name and xml
      properties:
        name: {type: string, description: a Task file of the library}
        xml: {type: string, description: a Task document}
        pool: {type: string, description: the pool that runs it (default the first resource)}
        priority: {type: number}
        params: {type: object, description: overrides of same-named Task/Action/aPlan parameters}
        targets:
          description: '{"name": objectId} or [{"name": …, "id": …}]'
          oneOf:
            - {type: object, additionalProperties: {type: integer}}
            - {type: array, items: {type: object, properties: {name: {type: string}, id: {type: integer}}}}
  parameters:
    pool: {name: pool, in: query, schema: {type: string}, description: the pool (default the first resource)}
    poolPath: {name: pool, in: path, required: true, schema: {type: string}}
    id: {name: id, in: path, required: true, schema: {type: integer, minimum: 0}}
  responses:
    Problem:
      description: a problem (RFC 9457)
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Json:
      description: OK
      content:
        application/json:
          schema: {type: object}
paths:
  /api/v1/status:
    get:
      summary: the robot, its pools (running Action, counts) and the liveness of its services
      responses: {"200": {$ref: "#/components/responses/Json"}}
  /api/v1/pause:
    post:
      summary: pause every pool (the running aPlans are paused, not aborted)
      security: [{bearer: []}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "401": {$ref: "#/components/responses/Problem"}, "503": {$ref: "#/components/responses/Problem"}}
  /api/v1/resume:
    post:
      summary: resume every pool
      security: [{bearer: []}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "401": {$ref: "#/components/responses/Problem"}}
  /api/v1/pools:
    get:
      summary: every pool with its state (Tasks, Actions with their λ terms, the running Action)
      responses: {"200": {$ref: "#/components/responses/Json"}}
  /api/v1/pools/{pool}:
    get:
      summary: one pool's state (the wire's pool.state)
      parameters: [{$ref: "#/components/parameters/poolPath"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "404": {$ref: "#/components/responses/Problem"}}
  /api/v1/pools/{pool}/actions:
    get:
      summary: the pool's Actions with their latest λ terms
      parameters: [{$ref: "#/components/parameters/poolPath"}]
      responses: {"200": {$ref: "#/components/responses/Json"}}
  /api/v1/pools/{pool}/actions/{id}:
    get:
      summary: one Action
      parameters: [{$ref: "#/components/parameters/poolPath"}, {$ref: "#/components/parameters/id"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "404": {$ref: "#/components/responses/Problem"}}
  /api/v1/pools/{pool}/pause:
    post:
      summary: pause one pool
      security: [{bearer: []}]
      parameters: [{$ref: "#/components/parameters/poolPath"}]
      responses: {"200": {$ref: "#/components/responses/Json"}}
  /api/v1/pools/{pool}/resume:
    post:
      summary: resume one pool
      security: [{bearer: []}]
      parameters: [{$ref: "#/components/parameters/poolPath"}]
      responses: {"200": {$ref: "#/components/responses/Json"}}
  /api/v1/pools/{pool}/policy:
    put:
      summary: 'switch the selection policy: {"policy": "…"}'
      security: [{bearer: []}]
      parameters: [{$ref: "#/components/parameters/poolPath"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "400": {$ref: "#/components/responses/Problem"}}
  /api/v1/tasks:
    get:
      summary: the Tasks of every pool (or of ?pool=), each with its pool
      parameters: [{$ref: "#/components/parameters/pool"}]
      responses: {"200": {$ref: "#/components/responses/Json"}}
    post:
      summary: start a Task from the library (name) or posted XML; 201 with {pool, task}
      security: [{bearer: []}]
      requestBody:
        content:
          application/json:
            schema: {$ref: "#/components/schemas/StartTask"}
      responses: {"201": {$ref: "#/components/responses/Json"}, "400": {$ref: "#/components/responses/Problem"}, "401": {$ref: "#/components/responses/Problem"}, "413": {$ref: "#/components/responses/Problem"}}
  /api/v1/tasks/{id}:
    get:
      summary: one Task
      parameters: [{$ref: "#/components/parameters/id"}, {$ref: "#/components/parameters/pool"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "404": {$ref: "#/components/responses/Problem"}}
    delete:
      summary: remove a Task (its running Action is aborted, its Actions and ELs removed)
      security: [{bearer: []}]
      parameters: [{$ref: "#/components/parameters/id"}, {$ref: "#/components/parameters/pool"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "404": {$ref: "#/components/responses/Problem"}}
  /api/v1/tasks/{id}/pause:
    post:
      summary: pause a Task (its running Action is aborted and re-runs on resume)
      security: [{bearer: []}]
      parameters: [{$ref: "#/components/parameters/id"}, {$ref: "#/components/parameters/pool"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "404": {$ref: "#/components/responses/Problem"}}
  /api/v1/tasks/{id}/resume:
    post:
      summary: resume a paused Task (clears a recoverable error)
      security: [{bearer: []}]
      parameters: [{$ref: "#/components/parameters/id"}, {$ref: "#/components/parameters/pool"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "404": {$ref: "#/components/responses/Problem"}}
  /api/v1/tasks/{id}/priority:
    put:
      summary: 'change a Task''s priority: {"priority": 3}'
      security: [{bearer: []}]
      parameters: [{$ref: "#/components/parameters/id"}, {$ref: "#/components/parameters/pool"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "400": {$ref: "#/components/responses/Problem"}}
  /api/v1/actions:
    post:
      summary: 'add a single Action: {"name"|"xml", "pool", "task"?, "priority"?, "params"?}; 201'
      security: [{bearer: []}]
      parameters: [{$ref: "#/components/parameters/pool"}]
      responses: {"201": {$ref: "#/components/responses/Json"}, "400": {$ref: "#/components/responses/Problem"}}
  /api/v1/actions/{id}:
    delete:
      summary: remove one Action
      security: [{bearer: []}]
      parameters: [{$ref: "#/components/parameters/id"}, {$ref: "#/components/parameters/pool"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "404": {$ref: "#/components/responses/Problem"}}
  /api/v1/listeners:
    get:
      summary: every Event Listener with its current value and threshold
      responses: {"200": {$ref: "#/components/responses/Json"}}
    post:
      summary: 'add an EL (the wire''s listener.add_el body: {"pool", "task"?, "el"?, "filename"|"spec"}); 201'
      security: [{bearer: []}]
      responses: {"201": {$ref: "#/components/responses/Json"}, "400": {$ref: "#/components/responses/Problem"}}
  /api/v1/listeners/{pool}/{task}/{el}:
    delete:
      summary: remove an EL (task 0 for an independent one)
      security: [{bearer: []}]
      parameters:
        - {$ref: "#/components/parameters/poolPath"}
        - {name: task, in: path, required: true, schema: {type: integer}}
        - {name: el, in: path, required: true, schema: {type: integer}}
      responses: {"200": {$ref: "#/components/responses/Json"}, "404": {$ref: "#/components/responses/Problem"}}
  /api/v1/listeners/{pool}/{task}/{el}/threshold:
    put:
      summary: 'change an EL''s threshold: {"threshold": 0.5}'
      security: [{bearer: []}]
      parameters:
        - {$ref: "#/components/parameters/poolPath"}
        - {name: task, in: path, required: true, schema: {type: integer}}
        - {name: el, in: path, required: true, schema: {type: integer}}
      responses: {"200": {$ref: "#/components/responses/Json"}, "404": {$ref: "#/components/responses/Problem"}}
  /api/v1/world/objects:
    get:
      summary: world-model objects, filtered by ?class=, ?name=, ?parent=
      responses: {"200": {$ref: "#/components/responses/Json"}}
    post:
      summary: create an object (the body is the object; id 0 or none takes the next free one); 201
      security: [{bearer: []}]
      responses: {"201": {$ref: "#/components/responses/Json"}, "400": {$ref: "#/components/responses/Problem"}}
  /api/v1/world/near:
    get:
      summary: objects within ?radius= metres of the world point ?x=&y=&z=, nearest first (?class= filters)
      responses: {"200": {$ref: "#/components/responses/Json"}, "400": {$ref: "#/components/responses/Problem"}}
  /api/v1/world/objects/{id}:
    get:
      summary: one object
      parameters: [{$ref: "#/components/parameters/id"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "404": {$ref: "#/components/responses/Problem"}}
    put:
      summary: replace an object (an operator's edit: tell the robot where something is); ?version= for optimistic locking
      security: [{bearer: []}]
      parameters: [{$ref: "#/components/parameters/id"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "404": {$ref: "#/components/responses/Problem"}, "409": {$ref: "#/components/responses/Problem"}}
    delete:
      summary: delete an object (?subtree=true with everything below it)
      security: [{bearer: []}]
      parameters: [{$ref: "#/components/parameters/id"}]
      responses: {"200": {$ref: "#/components/responses/Json"}, "409": {$ref: "#/components/responses/Problem"}}
  /api/v1/world/objects/{id}/picture:
    get:
      summary: an object's texture image (?side=front|back), as JPEG or PNG
      parameters: [{$ref: "#/components/parameters/id"}]
      responses:
        "200": {description: the image, content: {image/jpeg: {}, image/png: {}}}
        "404": {$ref: "#/components/responses/Problem"}
  /api/v1/world/x3d:
    get:
      summary: the world model as an X3D scene (?textures=false leaves the pictures out)
      responses:
        "200": {description: the scene, content: {model/x3d+xml: {}}}
  /api/v1/library:
    get:
      summary: the task library's files (tasks, actions, els, worktasks)
      responses: {"200": {$ref: "#/components/responses/Json"}}
  /api/v1/library/{kind}/{name}:
    get:
      summary: one library file's XML (kind is tasks, actions, els or worktasks)
      parameters:
        - {name: kind, in: path, required: true, schema: {type: string, enum: [tasks, actions, els, worktasks]}}
        - {name: name, in: path, required: true, schema: {type: string}}
      responses:
        "200": {description: the file, content: {application/xml: {}}}
        "400": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
  /api/v1/library/tasks/{name}/diagram.svg:
    get:
      summary: the Task drawn as the thesis' swimlane diagram (§5.6.2); ?pool= names the pool it starts in
      parameters: [{name: name, in: path, required: true, schema: {type: string}}]
      responses:
        "200": {description: the diagram, content: {image/svg+xml: {}}}
        "404": {$ref: "#/components/responses/Problem"}
        "422": {$ref: "#/components/responses/Problem"}
  /api/v1/library/validate:
    post:
      summary: validate a posted Task, Action, EL or aPlan (XML body, or {"xml", "name"}) with the file:line diagnostics of `actionpool validate`
      responses: {"200": {$ref: "#/components/responses/Json"}, "400": {$ref: "#/components/responses/Problem"}}
  /api/v1/events:
    get:
      summary: the live event stream (Server-Sent Events); resumes after Last-Event-ID; ?stream= filters by stream prefix
      responses:
        "200": {description: text/event-stream, content: {text/event-stream: {}}}
        "503": {$ref: "#/components/responses/Problem"}
  /healthz:
    get:
      summary: the liveness of every service (200 when all are alive, 503 otherwise)
      responses: {"200": {$ref: "#/components/responses/Json"}, "503": {$ref: "#/components/responses/Json"}}
  /metrics:
    get:
      summary: Prometheus text metrics (requests, latency histograms, selections, interruptions, queue lengths)
      responses:
        "200": {description: metrics, content: {text/plain: {}}}
